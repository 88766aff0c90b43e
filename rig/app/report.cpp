#include "rig/app/report.h"

#include <nlohmann/json.hpp>

#include "rig/db/fit_json.h"

namespace rig::app {

Report load_report(const db::Store& store, int64_t session_id, std::optional<int64_t> fit_id) {
  db::FitRecord fit = store.fit(session_id, fit_id);
  return {store.session(session_id), std::move(fit)};
}

nlohmann::json report_json(const Report& report) {
  return {{"session", report.session.id},
          {"fit", report.fit.id},
          {"created", report.fit.created},
          {"options", db::to_json(report.fit.options)},
          {"result", db::to_json(report.fit.result)}};
}

}  // namespace rig::app
