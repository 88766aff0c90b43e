// The store's sessions (store.cpp): creating, listing, reading one, its status.
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "rig/db/fit_json.h"
#include "rig/db/label_rule.h"
#include "rig/db/store.h"
#include "rig/solver/huge_pages.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {
namespace {

using solver::Vec3;

// Column lists shared by the SELECT and the function that reads its rows.
constexpr const char* kSessionColumns =
    "s.id, s.created, s.source, s.sensor, s.operator, s.notes, s.source_file, "
    "s.source_sha256, s.rig_profile, s.procedure, s.host, s.tool_version, s.status, "
    "s.status_reason, s.updated, "
    "s.pair_count, f.id, f.after_rms_nt, f.model, s.step_count, s.completed_count, "
    "s.field_count, s.uuid, s.origin_host, s.origin_path, s.origin_id, s.content_sha256 "
    "FROM sessions AS s "
    "LEFT JOIN fits AS f ON f.id = (SELECT max(id) FROM fits WHERE session_id = s.id) ";

SessionRecord read_session(const Statement& s) {
  SessionRecord r;
  r.id = s.get_int(0);
  r.created = s.get_text(1);
  r.source = s.get_text(2);
  r.sensor = s.get_optional_text(3);
  r.operator_name = s.get_optional_text(4);
  r.notes = s.get_optional_text(5);
  r.source_file = s.get_optional_text(6);
  r.source_sha256 = s.get_optional_text(7);
  r.rig_profile = s.get_optional_text(8);
  r.procedure = s.get_optional_text(9);
  r.host = s.get_optional_text(10);
  r.tool_version = s.get_text(11);
  r.status = session_status_from_string(s.get_text(12));
  r.status_reason = s.get_optional_text(13);
  r.updated = s.get_text(14);
  r.readings = static_cast<int>(s.get_int(15));
  r.latest_fit = s.get_optional_int(16);
  r.latest_fit_after_rms_nT = s.get_optional_double(17);
  if (r.latest_fit) {
    const std::string model = s.get_text(18);
    r.latest_fit_model = solver::model_from_string(model);
    if (!r.latest_fit_model)
      throw Error("unknown model '" + model + "' of fit " + std::to_string(*r.latest_fit),
                  SQLITE_CORRUPT);
  }
  r.steps = static_cast<int>(s.get_int(19));
  r.steps_completed = static_cast<int>(s.get_int(20));
  r.field_readings = static_cast<int>(s.get_int(21));
  r.uuid = s.get_text(22);
  if (!s.is_null(23)) {
    r.origin = SessionOrigin{s.get_text(23), s.get_text(24), s.get_int(25),
                             s.get_optional_text(26).value_or("")};
  }
  return r;
}

}  // namespace

int64_t Store::create_session(const NewSession& session) {
  // JSON (show --json, exports) can carry only UTF-8: refuse other bytes where they come in.
  for (const auto& [field, text] :
       {std::pair{"sensor", &session.sensor}, std::pair{"operator", &session.operator_name},
        std::pair{"notes", &session.notes}}) {
    if (*text && !valid_utf8(**text))
      throw std::invalid_argument(std::string(field) + " is not valid UTF-8");
  }
  auto insert_use = db_.cached(
      "INSERT INTO sessions (created, updated, source, sensor, operator, notes, "
      "source_file, source_sha256, rig_profile, procedure, host, tool_version, uuid) "
      "VALUES (?1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, utc_now_iso8601())
      .bind(2, session.source)
      .bind(3, session.sensor)
      .bind(4, session.operator_name)
      .bind(5, session.notes)
      .bind(6, session.source_file)
      .bind(7, session.source_sha256)
      .bind(8, session.rig_profile)
      .bind(9, session.procedure)
      .bind(10, session.host)
      .bind(11, session.tool_version)
      .bind(12, new_uuid());
  insert.step();
  const int64_t id = insert.get_int(0);
  insert.reset();
  return id;
}

void Store::set_source_sha256(int64_t session_id, const std::string& sha256) {
  auto update = db_.cached("UPDATE sessions SET source_sha256 = ? WHERE id = ?");
  update->bind(1, sha256).bind(2, session_id);
  update->run();
}

std::vector<SessionRecord> Store::sessions() const {
  auto query_use = db_.cached(std::string("SELECT ") + kSessionColumns + "ORDER BY s.id");
  Statement& query = *query_use;
  std::vector<SessionRecord> records;
  while (query.step()) records.push_back(read_session(query));
  return records;
}

std::optional<int64_t> Store::session_id_by_uuid(std::string_view uuid) const {
  auto query_use = db_.cached("SELECT id FROM sessions WHERE uuid = ?");
  query_use->bind(1, uuid);
  if (!query_use->step()) return std::nullopt;
  return query_use->get_int(0);
}

SessionRecord Store::session(int64_t id) const {
  auto query_use = db_.cached(std::string("SELECT ") + kSessionColumns + "WHERE s.id = ?");
  Statement& query = *query_use;
  query.bind(1, id);
  if (!query.step()) {
    throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
  }
  return read_session(query);
}

void Store::set_session_status(int64_t id, SessionStatus status,
                               std::optional<std::string> reason) {
  auto update_use = db_.cached(
      "UPDATE sessions SET status = ?, status_reason = ?, updated = ? "
      "WHERE id = ? RETURNING id");
  Statement& update = *update_use;
  update.bind(1, to_string(status)).bind(2, reason).bind(3, utc_now_iso8601()).bind(4, id);
  const bool found = update.step();
  update.reset();
  if (!found) throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
}

}  // namespace rig::db
