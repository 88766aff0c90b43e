// The fit's record of what it did about the drift (solver/drift_record.h), made where the
// fit is made, so that every reader (report, exports, certificate) reads it. Private to rig/app.
#pragma once

#include <cstdint>

#include "fit/drift_reference.h"
#include "rig/app/fit/session_fit.h"

namespace rig::app {

// From what the reference correction did.
solver::DriftRecord drift_record(const DriftOutcome& drift);

// The report's "without the correction" (issue 28, item 4): when the fit applied one, the same
// request fitted again with --drift none and its sets' before/after kept in result.drift. A
// refit, not the corrected model evaluated on the uncorrected readings: the question a reader
// asks is what the calibration would have been had the drift been left in, and a model fitted
// to corrected readings and judged on uncorrected ones answers neither that nor anything else.
void add_uncorrected_comparison(const db::Store& store, int64_t session_id,
                                const FitRequest& request, solver::FitResult& result);

}  // namespace rig::app
