// `rig fit --drift reference|none` (issue 28, item 3): the lab field's drift, logged by the
// reference magnetometer through the run, taken out of the paired model's references (the
// maths in solver/drift.h). Private to rig/app.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fit/sensor_frame.h"
#include "rig/app/fit/session_fit.h"
#include "rig/solver/drift.h"
#include "rig/solver/reading_columns.h"

namespace rig::app {

struct DriftOutcome {
  bool logged = false;   // the session has reference samples
  bool applied = false;  // the pairs were corrected
  int without_reference = 0;
  int scalar_only = 0;
  double moved_nT = 0.0;  // how far the field moved over the run (solver::track_range_nT)
};

// Corrects `pairs` (the session's, in reading_pairs order) when the request and the session
// allow: --drift reference, or by default when a reference was logged. Throws
// std::invalid_argument for --drift reference on a session without reference samples.
DriftOutcome correct_pairs_for_drift(const db::Store& store, const db::SessionRecord& session,
                                     const FitRequest& request, const SensorFrame& frame,
                                     solver::ReadingColumns& pairs);

// What the fit says about it: the correction applied and the readings it could not correct,
// or, without a correction, a warning when the field moved more than the fit's residual noise.
void add_drift_notes(const DriftOutcome& drift, solver::FitResult& result);

}  // namespace rig::app
