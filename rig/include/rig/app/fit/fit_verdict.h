// The quality gates (issue 12): a fit worse after than before, or outside its procedure's
// [acceptance] limits, is stored rejected with its reasons, and export refuses it.
#pragma once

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

}  // namespace rig::app
