#include "rig/app/review/report.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/app/common/cancel.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/fit/fits.h"
#include "rig/db/fit_json.h"

namespace rig::app {

FitBrief fit_brief(const db::FitHead& fit) {
  FitBrief b;
  b.id = fit.id;
  b.model = fit.model;
  if (fit.model != solver::to_string(solver::Model::kOrthogonality))  // it has no F^
    b.after_rms_nT = fit.after_rms_nT;
  b.standing = fit_standing(fit);
  b.standing_text = standing_text(fit);
  b.reasons = fit.reasons;
  return b;
}

std::string fit_brief_text(const FitBrief& fit) {
  std::string out = "fit " + std::to_string(fit.id) + " " + fit.model;
  if (fit.after_rms_nT) {
    char rms[48];
    std::snprintf(rms, sizeof rms, "%.1f", *fit.after_rms_nT);
    out += std::string(", after RMS ") + rms + " nT";
  }
  return out + ", " + fit.standing_text;
}

SessionFits session_fits(const db::Store& store, const db::SessionRecord& session) {
  SessionFits out;
  if (!session.latest_fit) return out;
  const db::SessionFitHeads heads = store.fit_heads(session.id);
  if (!heads.latest) return out;  // the fits went since the session row was read
  out.fit = fit_brief(heads.accepted ? *heads.accepted : *heads.latest);
  if (heads.accepted && heads.latest->id != heads.accepted->id)
    out.newer_candidate = fit_brief(*heads.latest);
  return out;
}

Report load_report(const db::Store& store, int64_t session_id, std::optional<int64_t> fit_id,
                   db::FitReadings readings) {
  db::SessionRecord session = store.session(session_id);
  const bool in_store = readings == db::FitReadings::kWithout;
  Report report;
  if (fit_id) {
    db::FitRecord fit = store.fit(session_id, fit_id, readings);
    report = {std::move(session), std::move(fit), std::nullopt, in_store};
  } else {
    SessionFits fits = session_fits(store, session);
    db::FitRecord fit =
        store.fit(session_id, fits.fit ? std::optional(fits.fit->id) : std::nullopt, readings);
    report = {std::move(session), std::move(fit), std::move(fits.newer_candidate), in_store};
  }
  report.uncertainty = check_uncertainty(store, report.session, report.fit);
  return report;
}

void visit_report_readings(const Report& report, const db::Store* store,
                           const std::stop_token& stop, const ReadingsVisit& visit) {
  throw_if_cancelled(stop);
  if (!report.readings_in_store) {
    const auto& readings = report.fit.result.readings;
    constexpr std::size_t kBlock = 1024;  // as the store's visit
    for (std::size_t first = 0; first < readings.size(); first += kBlock) {
      if (!visit(first,
                 std::span(readings).subspan(first, std::min(kBlock, readings.size() - first)), {}))
        return;
      throw_if_cancelled(stop);
    }
    return;
  }
  if (!store) throw std::logic_error("visit_report_readings: the readings are in the store");
  store->visit_fit_readings(report.session.id, report.fit.id,
                            [&](std::size_t first, auto readings, auto pairs) {
                              return visit(first, readings, pairs) && !stop.stop_requested();
                            });
  throw_if_cancelled(stop);
}

nlohmann::json fit_brief_json(const std::optional<FitBrief>& fit) {
  if (!fit) return nullptr;
  return {{"id", fit->id},
          {"model", fit->model},
          {"after_rms_nT", fit->after_rms_nT ? nlohmann::json(*fit->after_rms_nT) : nullptr},
          {"standing", to_string(fit->standing)},
          {"standing_text", fit->standing_text},
          {"reasons", fit->reasons}};
}

nlohmann::json report_json(const Report& report) { return report_json(report, true); }

nlohmann::json report_json(const Report& report, bool with_readings) {
  const db::FitRecord& fit = report.fit;
  return {{"session", report.session.id},
          {"fit", fit.id == 0 ? nlohmann::json(nullptr) : nlohmann::json(fit.id)},  // 0: not stored
          {"status", db::to_string(fit.status)},
          {"standing", to_string(fit_standing(fit))},
          {"standing_text", standing_text(fit)},
          {"reasons", fit.reasons},
          {"warnings", verdict_warnings(fit.result)},
          {"accepted_by", fit.accepted_by ? nlohmann::json(*fit.accepted_by) : nullptr},
          {"accepted_at", fit.accepted_at ? nlohmann::json(*fit.accepted_at) : nullptr},
          {"newer_candidate", fit_brief_json(report.newer_candidate)},
          {"created", report.fit.created},
          {"options", db::to_json(report.fit.options)},
          {"result", db::to_json(report.fit.result, with_readings)},
          {"uncertainty", report.uncertainty ? uncertainty_json(*report.uncertainty) : nullptr}};
}

}  // namespace rig::app
