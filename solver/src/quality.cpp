// Quality gates: the sets on which a fit's correction is worse than the raw readings.
#include "rig/solver/quality.h"

#include <cstdio>

namespace rig::solver {
namespace {

void check(const SetSummary& set, const std::string& where, std::vector<std::string>* reasons) {
  if (set.after.n == 0 || set.before.n == 0) return;
  if (set.after.rms <= set.before.rms) return;  // also reports a NaN after RMS as worse
  char text[160];
  std::snprintf(text, sizeof text, "after RMS %s %.1f nT is worse than before (%.1f nT)",
                where.c_str(), set.after.rms, set.before.rms);
  reasons->emplace_back(text);
}

}  // namespace

std::vector<std::string> reasons_worse_than_raw(const FitResult& result) {
  std::vector<std::string> reasons;
  check(result.fit_set, "on the fit set", &reasons);
  if (result.test_set) check(*result.test_set, "on the test set", &reasons);
  if (result.cross_validation) {
    const std::string method =
        result.cross_validation_method.empty() ? "" : " (" + result.cross_validation_method + ")";
    check(*result.cross_validation, "in cross-validation" + method, &reasons);
  }
  return reasons;
}

}  // namespace rig::solver
