// How much of the sphere a set of field directions covers: the share of the 20 equal-area faces
// of an icosahedron that the directions of measured - b fall into (0..1). The scalar model
// reports it itself; the application computes it for every model, for the acceptance limit
// `min_coverage` and the report.
#pragma once

#include <vector>

#include "rig/solver/reading.h"
#include "rig/solver/reading_columns.h"

namespace rig::solver {

double direction_coverage(const std::vector<Vec3>& measured_nT, const Vec3& b_nT);
// The same of the fit set's readings, without a copy of their fields.
double direction_coverage(const std::vector<ReadingPair>& readings, const Vec3& b_nT);
double direction_coverage(const ReadingColumns& readings, const Vec3& b_nT);

}  // namespace rig::solver
