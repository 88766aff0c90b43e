// Run leases (schema version 3): which process drives a running session. The decisions about
// a holder (alive, stale) are the caller's; here is only the SQL and its atomicity.
#include <sqlite3.h>

#include "rig/db/store.h"
#include "write_scope.h"

namespace rig::db {

namespace {

constexpr const char* kLeaseColumns =
    "session_id, host, pid, process_start, acquired, heartbeat FROM run_leases ";

RunLease read_lease(const Statement& s) {
  return {s.get_int(0), s.get_text(1), s.get_int(2), s.get_text(3), s.get_text(4), s.get_text(5)};
}

std::optional<RunLease> lease_of(const Database& db, int64_t session_id) {
  Statement query(db, std::string("SELECT ") + kLeaseColumns + "WHERE session_id = ?");
  query.bind(1, session_id);
  if (!query.step()) return std::nullopt;
  return read_lease(query);
}

}  // namespace

void Store::acquire_lease(const RunLease& lease,
                          const std::function<bool(const RunLease& holder)>& may_take_over) {
  // One write transaction: a second process waits for the lock and then sees our row.
  WriteScope scope(db_);
  require_session(lease.session_id);
  if (const auto holder = lease_of(db_, lease.session_id); holder) {
    const bool ours = holder->host == lease.host && holder->pid == lease.pid &&
                      holder->process_start == lease.process_start;
    if (!ours && !(may_take_over && may_take_over(*holder))) {
      throw LeaseHeld("session " + std::to_string(lease.session_id) + " is being run by pid " +
                          std::to_string(holder->pid) + " on " + holder->host + " (since " +
                          holder->acquired + ", last heartbeat " + holder->heartbeat + ")",
                      *holder);
    }
  }
  const std::string now = utc_now_iso8601();
  Statement upsert(db_,
                   "INSERT OR REPLACE INTO run_leases "
                   "(session_id, host, pid, process_start, acquired, heartbeat) "
                   "VALUES (?, ?, ?, ?, ?, ?)");
  upsert.bind(1, lease.session_id).bind(2, lease.host).bind(3, lease.pid);
  upsert.bind(4, lease.process_start).bind(5, now).bind(6, now);
  upsert.run();
  scope.commit();
}

bool Store::touch_lease(int64_t session_id, int64_t pid) {
  Statement update(db_,
                   "UPDATE run_leases SET heartbeat = ? WHERE session_id = ? AND pid = ? "
                   "RETURNING session_id");
  update.bind(1, utc_now_iso8601()).bind(2, session_id).bind(3, pid);
  const bool ours = update.step();
  update.reset();
  return ours;
}

void Store::release_lease(int64_t session_id, int64_t pid) noexcept {
  try {
    Statement remove(db_, "DELETE FROM run_leases WHERE session_id = ? AND pid = ?");
    remove.bind(1, session_id).bind(2, pid);
    remove.run();
  } catch (const Error&) {
    // A lease left behind is swept by the next rig command (the pid is gone by then).
  }
}

std::vector<RunLease> Store::leases() const {
  Statement query(db_, std::string("SELECT ") + kLeaseColumns + "ORDER BY session_id");
  std::vector<RunLease> out;
  while (query.step()) out.push_back(read_lease(query));
  return out;
}

bool Store::interrupt_abandoned(int64_t session_id, int64_t pid, const std::string& reason) {
  WriteScope scope(db_);
  // The leased session and, when it leads a batch (schema v11), the other sessions of that run:
  // one lease covers the table, so the run's death leaves every one of them interrupted.
  Statement running(db_,
                    "SELECT id FROM sessions WHERE status = 'running' AND (id = ? OR id IN "
                    "(SELECT m.session_id FROM batch_sensors AS m JOIN batch_sensors AS lead "
                    "ON lead.batch_id = m.batch_id WHERE lead.session_id = ?)) ORDER BY id");
  running.bind(1, session_id).bind(2, session_id);
  std::vector<int64_t> sessions;
  while (running.step()) sessions.push_back(running.get_int(0));
  if (sessions.empty()) return false;
  const auto holder = lease_of(db_, session_id);
  if ((holder ? holder->pid : 0) != pid) return false;  // taken over meanwhile
  Statement remove(db_, "DELETE FROM run_leases WHERE session_id = ?");
  remove.bind(1, session_id);
  remove.run();
  for (const int64_t id : sessions) {
    set_session_status(id, SessionStatus::kInterrupted, reason);
    add_event(id, "interrupted", reason);
  }
  scope.commit();
  return true;
}

}  // namespace rig::db
