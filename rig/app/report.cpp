#include "rig/app/report.h"

#include <nlohmann/json.hpp>

#include "rig/db/fit_json.h"

namespace rig::app {

Report load_report(const db::Store& store, int64_t session_id, std::optional<int64_t> fit_id) {
  db::FitRecord fit = store.fit(session_id, fit_id);
  return {store.session(session_id), std::move(fit)};
}

nlohmann::json report_json(const Report& report) {
  const db::FitRecord& fit = report.fit;
  return {{"session", report.session.id},
          {"fit", fit.id == 0 ? nlohmann::json(nullptr) : nlohmann::json(fit.id)},  // 0: not stored
          {"status", db::to_string(fit.status)},
          {"reasons", fit.reasons},
          {"accepted_by", fit.accepted_by ? nlohmann::json(*fit.accepted_by) : nullptr},
          {"accepted_at", fit.accepted_at ? nlohmann::json(*fit.accepted_at) : nullptr},
          {"created", report.fit.created},
          {"options", db::to_json(report.fit.options)},
          {"result", db::to_json(report.fit.result)}};
}

}  // namespace rig::app
