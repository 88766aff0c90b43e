#include "rig/app/central/push.h"

#include <future>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "common/process.h"
#include "rig/app/common/store_access.h"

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
  // The server starts a backend for the connection (about 20 ms) while the rig's file opens.
  std::future<db::Store> connecting = std::async(std::launch::async, [&request] {
    return db::Store(request.central, db::Database::Mode::kReadWrite);
  });
  db::Store local = open_store(request.database, StoreAccess::kRead);
  PushReport report;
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
  // The first session is read from the rig's file while the connection is still being made.
  std::optional<db::PushSource> first;
  if (!ids.empty()) first.emplace(local, ids.front());
  db::Store central = connecting.get();
  report.central = central.database().path().string();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (k == 0) {
      report.pushed.push_back(db::push_session(*first, central, origin));
      first.reset();  // its read transaction ends before the next session's begins
    } else {
      report.pushed.push_back(db::push_session(local, ids[k], central, origin));
    }
  }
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
