#include "export/export_common.h"

#include <cstdio>
#include <stdexcept>

#include "rig/app/fit/fits.h"
#include "rig/app/common/text_escape.h"

namespace rig::app::internal {

Correction deployed_correction(const solver::FitResult& r) {
  if (r.composition) return {r.composition->M, r.composition->b};
  return {r.M, r.b};
}

void require_correction(const db::FitRecord& fit, const char* format) {
  if (fit.result.model == solver::Model::kOrthogonality)
    throw std::invalid_argument(
        "fit " + std::to_string(fit.id) +
        " is an orthogonality fit: it has C but no correction to export as " + format +
        "; use --format json");
}

std::string exact(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string provenance(const Report& report) {
  const solver::FitResult& r = report.fit.result;
  return "session " + std::to_string(report.session.id) + ", fit " + std::to_string(report.fit.id) +
         " (" + std::string(solver::to_string(r.model)) + ", " +
         std::string(solver::to_string(r.loss)) +
         (r.composition ? ", composed with the sensor's own calibration" : "") + "), " +
         report.fit.created;
}

std::string standing_comment(const db::FitRecord& fit) {
  std::string text = "Fit status: " + standing_text(fit);
  const FitStanding standing = fit_standing(fit);
  if (standing == FitStanding::kCandidate) text += " (not accepted: review it before deploying)";
  if (standing == FitStanding::kGatesOverridden || standing == FitStanding::kRejected)
    text = "WARNING: " + text;
  return text;
}

std::vector<std::pair<std::string, std::string>> standing_rows(const db::FitRecord& fit) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("fit_status", std::string(to_string(fit_standing(fit))));
  if (fit.accepted_by) rows.emplace_back("accepted_by", *fit.accepted_by);
  if (fit.accepted_at) rows.emplace_back("accepted_at", *fit.accepted_at);
  for (const auto& reason : fit.reasons) rows.emplace_back("gate_reason", reason);
  return rows;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

const solver::Vec3& raw_of(const RawReadings& raw, const solver::ReadingResult& reading) {
  const auto it = raw.find(reading.label);
  if (it == raw.end())
    throw std::invalid_argument("reading " + reading.label +
                                " of the fit has no stored raw reading in its session");
  return it->second;
}

std::vector<ReadingTruth> reading_truths(const Report& report, const RawReadings& raw) {
  const solver::FitResult& r = report.fit.result;
  std::optional<double> lab_total;
  if (r.composition) {
    if (!report.fit.options.lab_field)
      throw std::invalid_argument("fit " + std::to_string(report.fit.id) +
                                  " is composed but was stored without its lab field");
    lab_total = report.fit.options.lab_field->field_nT.norm();
  }
  std::vector<ReadingTruth> out;
  out.reserve(r.readings.size());
  for (const auto& reading : r.readings) {
    const solver::Vec3& fm = raw_of(raw, reading);
    // The stored error is the carrier stage's for a composed fit: its truth is |B_lab|.
    const double truth = lab_total ? *lab_total : (r.M * (fm - r.b)).norm() - reading.after_nT;
    out.push_back({&reading, &fm, truth});
  }
  return out;
}

}  // namespace rig::app::internal
