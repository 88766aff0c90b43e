// The quality gates (issue 12): a fit worse after than before, or outside its procedure's
// [acceptance] limits, is stored rejected with its reasons, and export refuses it.
#pragma once

#include <string>
#include <vector>

#include "rig/db/store.h"
#include "rig/procedures/procedure.h"
#include "rig/solver/fit.h"

namespace rig::app {

// Rejected, with one sentence per reason, when:
//   - the after RMS on the fit set, the test set or cross-validated is worse than before;
//   - it breaks a limit of `acceptance` (max after RMS on any of those sets, max |after| of a
//     reading that is not an outlier, max condition number, min sphere coverage).
// A candidate otherwise. Orthogonality fits (no before/after) meet only the condition limit.
db::FitVerdict judge_fit(const solver::FitResult& result, const procedures::Acceptance& acceptance);

// What the verdict says beside the gates, failing none of them (issue 26, item 12): each
// parameter the readings do not determine, its standard error larger than its value's
// magnitude, e.g. "b1: not determined by these readings (17.89 +- 402.50 nT)". A warning and
// not a gate (docs/calibration-models.md, "Parameters not determined"): the gates judge the
// errors a correction leaves, which may still be small at the attitudes measured.
std::vector<std::string> verdict_warnings(const solver::FitResult& result);

}  // namespace rig::app
