// What the export formats share (private to rig/app): the correction a deployed sensor applies
// and the refusal of fits that have none.
#pragma once

#include <string>

#include "rig/app/report.h"
#include "rig/solver/fit.h"

namespace rig::app::internal {

// The correction a deployed sensor applies: the composed one when the fit has it.
struct Correction {
  const solver::Mat3& M;
  const solver::Vec3& b;
};
Correction deployed_correction(const solver::FitResult& r);

// Throws std::invalid_argument for an orthogonality fit (it has C but no correction).
void require_correction(const db::FitRecord& fit, const char* format);

// printf %.17g: the double round-trips.
std::string exact(double value);

// The first line of every exported text file: what it is, from which session and fit.
std::string provenance(const Report& report);

}  // namespace rig::app::internal
