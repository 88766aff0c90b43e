// The drift term of the certificate (certificate_drift.h). A corrected reading's lab field is
// the site's plus the smoothed reference's variation, and what the smoothing leaves of the
// reference's own noise, correction_sigma_nT per axis, is in every corrected reading. It is
// not averaged away over the readings: the smoothed track's error is correlated over the run
// (the smoother follows a random walk), so over the readings it acts like an error of the
// offsets, and of any corrected total, of that size. It is combined as the certificate
// combines its terms: standard uncertainties in quadrature, then U = k u.
#include "export/certificate_drift.h"

#include <cmath>
#include <cstdio>

#include "rig/app/review/drift_report.h"

namespace rig::app::internal {

void add_drift_term(const solver::FitResult& r, Certificate& c) {
  // Only a session with a reference (a record) has a drift row: the page stays one A4 sheet for
  // every other (tests/browser/certificate_browser_test.cpp).
  if (!r.drift) return;
  c.drift = drift_statement(r);
  if (!r.drift->correction_sigma_nT) return;
  const double U = kCoverageFactor * *r.drift->correction_sigma_nT;
  c.drift_U_nT = U;
  const auto combined = [U](double other_U) { return std::hypot(other_U, U); };
  for (auto& p : c.correction)
    if (p.unit == "nT") p.expanded_uncertainty = combined(p.expanded_uncertainty);
  for (auto& result : c.results) {
    result.after_rms_U_nT = combined(result.after_rms_U_nT);
    result.field_U_max_nT = combined(result.field_U_max_nT);
  }
}

std::string drift_term_text(const Certificate& c) {
  if (!c.drift_U_nT) return "";
  char text[48];
  std::snprintf(text, sizeof text, "%.2f", *c.drift_U_nT);
  return std::string(". Its term of the budget: U = ") + text +
         " nT (k = 2), combined in quadrature into the U of b and of the errors below";
}

}  // namespace rig::app::internal
