// Batches (schema v11, issue 29): the sessions of one run of several sensors.
#include <sqlite3.h>

#include "rig/db/store.h"
#include "write_scope.h"

namespace rig::db {

int64_t Store::create_batch(std::span<const BatchMember> members,
                            const std::optional<std::string>& host) {
  if (members.empty()) throw std::invalid_argument("a batch needs at least one session");
  WriteScope scope(db_);
  Statement batch(db_, "INSERT INTO batches (created, host) VALUES (?, ?) RETURNING id");
  batch.bind(1, utc_now_iso8601()).bind(2, host);
  batch.step();
  const int64_t id = batch.get_int(0);
  batch.reset();
  Statement member(db_,
                   "INSERT INTO batch_sensors (batch_id, position, slot, session_id) "
                   "VALUES (?, ?, ?, ?)");
  for (std::size_t i = 0; i < members.size(); ++i) {
    require_session(members[i].session_id);
    member.reset();
    member.bind(1, id).bind(2, static_cast<int64_t>(i)).bind(3, members[i].slot);
    member.bind(4, members[i].session_id);
    member.run();
  }
  scope.commit();
  return id;
}

BatchRecord Store::batch(int64_t id) const {
  Statement head(db_, "SELECT id, created, host FROM batches WHERE id = ?");
  head.bind(1, id);
  if (!head.step()) throw NotFound("no batch " + std::to_string(id) + " in " + db_.path().string());
  BatchRecord out;
  out.id = head.get_int(0);
  out.created = head.get_text(1);
  out.host = head.get_optional_text(2);
  Statement members(db_,
                    "SELECT slot, session_id FROM batch_sensors WHERE batch_id = ? "
                    "ORDER BY position");
  members.bind(1, id);
  while (members.step()) out.members.push_back({members.get_text(0), members.get_int(1)});
  return out;
}

std::optional<int64_t> Store::batch_of(int64_t session_id) const {
  // The central store does not carry batches yet (docs/batches.md): a pushed session arrives
  // as the session it is, in no batch.
  if (db_.backend() == Backend::kPostgres) return std::nullopt;
  Statement query(db_, "SELECT batch_id FROM batch_sensors WHERE session_id = ?");
  query.bind(1, session_id);
  if (!query.step()) return std::nullopt;
  return query.get_int(0);
}

}  // namespace rig::db
