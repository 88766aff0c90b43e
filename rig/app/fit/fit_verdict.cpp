#include "rig/app/fit/fit_verdict.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "rig/solver/quality.h"

namespace rig::app {

namespace {

std::string nT(double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.1f nT", value);
  return text;
}

struct NamedSet {
  const char* name;
  const solver::SetSummary* summary;
};

std::vector<NamedSet> sets_of(const solver::FitResult& r) {
  std::vector<NamedSet> sets{{"the fit set", &r.fit_set}};
  if (r.test_set && r.test_set->after.n > 0) sets.push_back({"the test set", &*r.test_set});
  if (r.cross_validation && r.cross_validation->after.n > 0)
    sets.push_back({"cross-validation", &*r.cross_validation});
  return sets;
}

void judge_errors(const solver::FitResult& r, const procedures::Acceptance& a,
                  std::vector<std::string>& reasons) {
  for (auto& reason : solver::reasons_worse_than_raw(r)) reasons.push_back(std::move(reason));
  for (const auto& [name, s] : sets_of(r)) {
    if (s->after.n == 0) continue;
    if (a.max_after_rms_nT && s->after.rms > *a.max_after_rms_nT)
      reasons.push_back(std::string("after RMS on ") + name + " " + nT(s->after.rms) +
                        " is above the procedure's max_after_rms_nT " + nT(*a.max_after_rms_nT));
  }
  if (!a.max_abs_error_nT) return;
  const solver::ReadingResult* worst = nullptr;
  for (const auto& reading : r.readings) {
    if (reading.outlier) continue;
    if (!worst || std::abs(reading.after_nT) > std::abs(worst->after_nT)) worst = &reading;
  }
  if (worst && std::abs(worst->after_nT) > *a.max_abs_error_nT)
    reasons.push_back("reading " + worst->label + " is left with an error of " +
                      nT(worst->after_nT) + ", beyond the procedure's max_abs_error_nT " +
                      nT(*a.max_abs_error_nT));
}

}  // namespace

db::FitVerdict judge_fit(const solver::FitResult& result,
                         const procedures::Acceptance& acceptance) {
  db::FitVerdict verdict;
  std::vector<std::string>& reasons = verdict.reasons;
  if (result.model != solver::Model::kOrthogonality) judge_errors(result, acceptance, reasons);
  if (acceptance.max_condition && result.condition_number > *acceptance.max_condition) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "condition number %.3g is above the procedure's max_condition %.3g",
                  result.condition_number, *acceptance.max_condition);
    reasons.push_back(text);
  }
  if (acceptance.min_coverage && result.sphere_coverage &&
      *result.sphere_coverage < *acceptance.min_coverage) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the field directions cover %.0f %% of the sphere, below the procedure's "
                  "min_coverage %.0f %%",
                  *result.sphere_coverage * 100, *acceptance.min_coverage * 100);
    reasons.push_back(text);
  }
  if (!reasons.empty()) verdict.status = db::FitStatus::kRejected;
  return verdict;
}

std::vector<std::string> verdict_warnings(const solver::FitResult& result) {
  std::vector<std::string> out;
  const bool angles = result.model == solver::Model::kOrthogonality;
  for (const solver::Parameter& p : result.parameters) {
    if (!(p.std_error > std::abs(p.value))) continue;  // 0 (no degrees of freedom) or NaN: unknown
    // b1..b3 are fields in nT; the orthogonality fit's parameters are angles (as in the report).
    const bool field = !angles && !p.name.empty() && p.name[0] == 'b';
    const int decimals = field || angles ? 2 : 6;
    char text[160];
    std::snprintf(text, sizeof text, "%s: not determined by these readings (%.*f +- %.*f%s)",
                  p.name.c_str(), decimals, p.value, decimals, p.std_error,
                  angles  ? " deg"
                  : field ? " nT"
                          : "");
    out.push_back(text);
  }
  return out;
}

}  // namespace rig::app
