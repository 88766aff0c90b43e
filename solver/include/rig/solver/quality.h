// Quality gates on a fit (issue 12, item 2): is the correction worse than no correction?
#pragma once

#include <string>
#include <vector>

#include "rig/solver/fit.h"

namespace rig::solver {

// The reasons `result` is worse than the raw data, one sentence each, in the order fit set,
// test set, cross-validation; empty when there are none. A set counts when it has readings and
// its after RMS (|F^| - |F|) is above its before RMS (|Fm| - |F|) over the same readings (or is
// not a number), e.g.
//   "after RMS on the test set 4585.0 nT is worse than before (1678.2 nT)"
//   "after RMS in cross-validation (leave-one-out) 12.3 nT is worse than before (11.9 nT)"
// Reads only the per-set statistics the result carries (fit_set, test_set, cross_validation).
std::vector<std::string> reasons_worse_than_raw(const FitResult& result);

}  // namespace rig::solver
