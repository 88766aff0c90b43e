#include "rig/app/push.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "process.h"
#include "rig/app/store_access.h"

namespace rig::app {

namespace {

db::PushOrigin origin_of(const std::filesystem::path& database) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::weakly_canonical(database, ec);
  return {host_name(), (ec ? std::filesystem::absolute(database) : absolute).string()};
}

}  // namespace

PushReport push_sessions(const PushRequest& request) {
  if (request.central.empty())
    throw std::invalid_argument(
        "no central store given: rig push --to postgresql://HOST/DB (or set $RIG_CENTRAL)");
  if (!db::is_central_location(request.central))
    throw std::invalid_argument("--to " + request.central +
                                ": the central store is a postgresql:// URL");
  if (db::is_central_location(request.database.native()))
    throw std::invalid_argument("rig push copies from a rig's SQLite file (--db FILE), not from " +
                                db::redacted_location(request.database.native()));
  db::Store local = open_store(request.database, StoreAccess::kRead);
  db::Store central(request.central, db::Database::Mode::kReadWrite);
  PushReport report;
  report.central = central.database().path().string();
  const db::PushOrigin origin = origin_of(request.database);
  std::vector<int64_t> ids = request.sessions;
  if (ids.empty()) {
    for (const auto& s : local.sessions()) {
      if (db::pushable(s)) {
        ids.push_back(s.id);
      } else {
        report.skipped.push_back({s.id, "it is " + std::string(db::to_string(s.status))});
      }
    }
  }
  for (const int64_t id : ids)
    report.pushed.push_back(db::push_session(local, id, central, origin));
  return report;
}

nlohmann::json push_report_json(const PushReport& report) {
  nlohmann::json pushed = nlohmann::json::array();
  for (const auto& r : report.pushed) {
    pushed.push_back({{"session", r.local_id},
                      {"uuid", r.uuid},
                      {"central_id", r.central_id},
                      {"outcome", db::to_string(r.outcome)},
                      {"content_sha256", r.content_sha256},
                      {"rows", r.rows},
                      {"notes", r.notes}});
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : report.skipped) skipped.push_back({{"session", s.id}, {"reason", s.reason}});
  return {{"central", report.central}, {"pushed", pushed}, {"skipped", skipped}};
}

}  // namespace rig::app
