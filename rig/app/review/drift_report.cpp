// The report's drift section and the exports' statement (drift_report.h).
#include "rig/app/review/drift_report.h"

#include <cstdio>

namespace rig::app {
namespace {

std::string drift_nt(double value, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f nT", decimals, value);
  return text;
}

std::string drift_moved(const solver::DriftRecord& d) {
  return "the field moved " + drift_nt(d.moved_nT, 1) + " over the run";
}

std::string drift_uncorrected_readings(const solver::DriftRecord& d) {
  std::string out;
  if (d.without_reference > 0)
    out += "; " + std::to_string(d.without_reference) +
           " readings had no reference (a gap) and are uncorrected";
  if (d.scalar_only > 0)
    out += "; " + std::to_string(d.scalar_only) +
           " readings had a reference total only and are uncorrected";
  return out;
}

}  // namespace

std::string drift_statement(const solver::FitResult& result) {
  constexpr const char* kHead = "drift correction: ";
  // A fit records its correction when the session logged a reference (or a later method
  // applied one); without a record none was applied.
  if (!result.drift)
    return std::string(kHead) +
           "none (no reference magnetometer logged, or a fit made before rig recorded it)";
  const solver::DriftRecord& d = *result.drift;
  if (!solver::drift_corrected(d)) {
    if (!d.reference_logged) return std::string(kHead) + "none (no reference magnetometer logged)";
    return std::string(kHead) + "none, although a reference magnetometer was logged (" +
           drift_moved(d) + ")";
  }
  std::string out = kHead + d.correction + " (";
  if (d.correction == "reference") out += "the reference magnetometer's variation taken out; ";
  out += drift_moved(d);
  if (d.reference_noise_nT)
    out += "; the reference's own noise " + drift_nt(*d.reference_noise_nT, 2);
  if (d.correction_sigma_nT)
    out += ", " + drift_nt(*d.correction_sigma_nT, 2) + " per axis left in a corrected reading";
  for (const auto& [name, value] : d.figures) {
    char text[48];
    std::snprintf(text, sizeof text, "%.6g", value);
    out += "; " + name + " " + text;
  }
  return out + drift_uncorrected_readings(d) + ")";
}

std::optional<DriftReport> drift_report(const solver::FitResult& result) {
  if (!result.drift) return std::nullopt;
  const solver::DriftRecord& d = *result.drift;
  DriftReport out{d.correction, drift_statement(result), {}};
  if (!solver::drift_corrected(d)) return out;
  const std::string with = "with the correction (" + d.correction + ")";
  const std::string without = "without (refit, --drift none)";
  out.rows.push_back({"fit", with, result.fit_set});
  if (d.uncorrected_fit_set) out.rows.push_back({"fit", without, *d.uncorrected_fit_set});
  if (result.test_set) out.rows.push_back({"test", with, *result.test_set});
  if (d.uncorrected_test_set) out.rows.push_back({"test", without, *d.uncorrected_test_set});
  return out;
}

}  // namespace rig::app
