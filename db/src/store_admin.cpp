// Session administration (issue 14): finding sessions page by page, tags, notes, the sensor
// serial, and deleting a session. Every change is one write transaction together with the
// event that records it, so that the session's history says who changed what.
#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "rig/db/store.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {

namespace {

constexpr std::size_t kMaxTagBytes = 64;
constexpr std::size_t kMaxNotesBytes = 64 * 1024;
constexpr std::size_t kMaxSensorBytes = 256;

// Text a person typed into a field of its own: valid UTF-8, bounded, no control characters
// (a newline in a serial or a tag is a paste gone wrong, and it would break every table).
void check_field(std::string_view field, std::string_view text, std::size_t max_bytes,
                 bool multiline) {
  if (!valid_utf8(text)) throw std::invalid_argument(std::string(field) + " is not valid UTF-8");
  if (text.size() > max_bytes)
    throw std::invalid_argument(std::string(field) + " is longer than " +
                                std::to_string(max_bytes) + " bytes");
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !(multiline && (c == '\n' || c == '\t'))) || c == 0x7f)
      throw std::invalid_argument(std::string(field) + " has a control character");
  }
}

void check_tag(const std::string& tag) {
  if (tag.empty()) throw std::invalid_argument("a tag must not be empty");
  check_field("tag '" + tag + "'", tag, kMaxTagBytes, false);
  if (std::isspace(static_cast<unsigned char>(tag.front())) ||
      std::isspace(static_cast<unsigned char>(tag.back())))
    throw std::invalid_argument("tag '" + tag + "' begins or ends with a space");
}

void insert_event(const Database& db, int64_t session_id, std::string_view kind,
                  const std::string& message) {
  auto insert_use =
      db.cached("INSERT INTO events (session_id, time, kind, message) VALUES (?, ?, ?, ?)");
  Statement& insert = *insert_use;
  insert.bind(1, session_id).bind(2, utc_now_iso8601()).bind(3, kind).bind(4, message);
  insert.run();
}

std::string quoted(const std::optional<std::string>& text) {
  return text ? "'" + *text + "'" : std::string("none");
}

// The filters of find_sessions as one statement: a filter not given is NULL and matches all.
// (The casts tell PostgreSQL the parameters' type, which `? IS NULL` alone does not.)
constexpr const char* kSessionFilter =
    "FROM sessions AS s "
    "WHERE (CAST(?1 AS TEXT) IS NULL OR instr(s.sensor, ?1) > 0) "
    "AND (CAST(?2 AS TEXT) IS NULL OR s.status = ?2) "
    "AND (CAST(?3 AS TEXT) IS NULL OR s.created >= ?3) "
    "AND (CAST(?4 AS TEXT) IS NULL OR s.created < ?4) "
    "AND (CAST(?5 AS TEXT) IS NULL OR EXISTS (SELECT 1 FROM session_tags AS t "
    "                           WHERE t.session_id = s.id AND t.tag = ?5)) ";

void bind_filter(Statement& s, const SessionQuery& q) {
  s.bind(1, q.sensor);
  if (q.status)
    s.bind(2, to_string(*q.status));
  else
    s.bind_null(2);
  s.bind(3, q.created_from).bind(4, q.created_to).bind(5, q.tag);
}

}  // namespace

// Top-level keys of a TOML document come before its first [table] header; the name is the
// `name` key among them, a basic string without escapes (what procedure files hold).
std::string procedure_name(std::string_view text) {
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    line.remove_prefix(first);
    if (line.front() == '#') continue;
    if (line.front() == '[') return {};
    if (!line.starts_with("name")) continue;
    line.remove_prefix(4);
    const auto eq = line.find_first_not_of(" \t");
    if (eq == std::string_view::npos || line[eq] != '=') continue;
    line.remove_prefix(eq + 1);
    const auto open = line.find_first_not_of(" \t");
    if (open == std::string_view::npos || line[open] != '"') return {};
    const auto close = line.find('"', open + 1);
    if (close == std::string_view::npos) return {};
    return std::string(line.substr(open + 1, close - open - 1));
  }
  return {};
}

SessionSearch Store::find_sessions(const SessionQuery& query, int64_t offset, int64_t limit) const {
  if (offset < 0 || limit < 0) throw std::invalid_argument("offset and limit must be >= 0");
  SessionSearch out;
  std::vector<int64_t> ids;
  if (!query.procedure) {
    auto count_use = db_.cached(std::string("SELECT count(*) ") + kSessionFilter);
    bind_filter(*count_use, query);
    count_use->step();
    out.total = count_use->get_int(0);
    auto page_use = db_.cached(std::string("SELECT s.id ") + kSessionFilter +
                               "ORDER BY s.id DESC LIMIT ?6 OFFSET ?7");
    bind_filter(*page_use, query);
    page_use->bind(6, limit).bind(7, offset);
    while (page_use->step()) ids.push_back(page_use->get_int(0));
  } else {
    // The procedure's name is in its TOML text, which SQL cannot read: the other filters
    // narrow the sessions in SQL, and the names are read here, one text at a time.
    auto scan_use = db_.cached(std::string("SELECT s.id, s.procedure ") + kSessionFilter +
                               "ORDER BY s.id DESC");
    bind_filter(*scan_use, query);
    while (scan_use->step()) {
      if (scan_use->is_null(1)) continue;
      if (procedure_name(scan_use->get_text(1)) != *query.procedure) continue;
      if (out.total >= offset && out.total < offset + limit) ids.push_back(scan_use->get_int(0));
      ++out.total;
    }
  }
  out.sessions.reserve(ids.size());
  for (const int64_t id : ids) out.sessions.push_back(session(id));
  return out;
}

std::vector<std::string> Store::tags(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached("SELECT tag FROM session_tags WHERE session_id = ? ORDER BY tag");
  query_use->bind(1, session_id);
  std::vector<std::string> out;
  while (query_use->step()) out.push_back(query_use->get_text(0));
  return out;
}

std::vector<std::string> Store::add_tags(int64_t session_id, std::span<const std::string> tags,
                                         const std::string& by) {
  for (const auto& tag : tags) check_tag(tag);
  {
    WriteScope scope(db_);
    require_session(session_id);
    auto insert_use = db_.cached(
        "INSERT INTO session_tags (session_id, tag, created) VALUES (?, ?, ?) "
        "ON CONFLICT DO NOTHING RETURNING tag");
    std::string added;
    for (const auto& tag : tags) {
      Statement& insert = *insert_use;
      insert.bind(1, session_id).bind(2, tag).bind(3, utc_now_iso8601());
      if (insert.step()) added += (added.empty() ? "'" : ", '") + tag + "'";
      insert.reset();
      insert.clear_bindings();
    }
    if (!added.empty()) insert_event(db_, session_id, "tagged", added + " by " + by);
    scope.commit();
  }
  return this->tags(session_id);
}

std::vector<std::string> Store::remove_tags(int64_t session_id, std::span<const std::string> tags,
                                            const std::string& by) {
  {
    WriteScope scope(db_);
    require_session(session_id);
    auto remove_use =
        db_.cached("DELETE FROM session_tags WHERE session_id = ? AND tag = ? RETURNING tag");
    std::string removed;
    for (const auto& tag : tags) {
      Statement& remove = *remove_use;
      remove.bind(1, session_id).bind(2, tag);
      if (remove.step()) removed += (removed.empty() ? "'" : ", '") + tag + "'";
      remove.reset();
      remove.clear_bindings();
    }
    if (!removed.empty()) insert_event(db_, session_id, "untagged", removed + " by " + by);
    scope.commit();
  }
  return this->tags(session_id);
}

void Store::set_notes(int64_t session_id, const std::string& notes, const std::string& by) {
  check_field("notes", notes, kMaxNotesBytes, true);
  WriteScope scope(db_);
  const SessionRecord before = session(session_id);  // NotFound
  auto update_use = db_.cached("UPDATE sessions SET notes = ? WHERE id = ?");
  update_use->bind(1, notes.empty() ? std::optional<std::string>() : notes).bind(2, session_id);
  update_use->run();
  insert_event(db_, session_id, "notes",
               "notes set by " + by + " (before: " + quoted(before.notes) + ")");
  scope.commit();
}

void Store::set_sensor(int64_t session_id, const std::string& sensor, const std::string& by) {
  check_field("sensor", sensor, kMaxSensorBytes, false);
  WriteScope scope(db_);
  const SessionRecord before = session(session_id);  // NotFound
  auto update_use = db_.cached("UPDATE sessions SET sensor = ? WHERE id = ?");
  update_use->bind(1, sensor.empty() ? std::optional<std::string>() : sensor).bind(2, session_id);
  update_use->run();
  insert_event(db_, session_id, "sensor",
               "sensor corrected from " + quoted(before.sensor) + " to " +
                   quoted(sensor.empty() ? std::optional<std::string>() : sensor) + " by " + by);
  scope.commit();
}

void Store::delete_session(int64_t session_id) {
  // Its own transaction, never a savepoint: a deletion is all of the session or nothing.
  if (in_transaction()) throw std::logic_error("delete_session inside a caller's transaction");
  Transaction transaction(db_);
  require_session(session_id);
  {
    auto lease_use = db_.cached(
        "SELECT host, pid, process_start, acquired, heartbeat "
        "FROM run_leases WHERE session_id = ?");
    Statement& lease = *lease_use;
    lease.bind(1, session_id);
    if (lease.step()) {
      const RunLease holder{session_id,        lease.get_text(0), lease.get_int(1),
                            lease.get_text(2), lease.get_text(3), lease.get_text(4)};
      throw LeaseHeld("session " + std::to_string(session_id) + " is being run by pid " +
                          std::to_string(holder.pid) + " on " + holder.host +
                          ": it cannot be deleted while it runs",
                      holder);
    }
  }
  // The session row goes first, with the foreign keys checked at commit: the trigger that
  // recounts a session on each deleted step then finds no session to update, instead of
  // recounting it once per step (quadratic in the steps of a large session).
  db_.execute(db_.backend() == Backend::kPostgres ? "SET CONSTRAINTS ALL DEFERRED"
                                                  : "PRAGMA defer_foreign_keys = ON");
  for (const char* sql :
       {"DELETE FROM sessions WHERE id = ?1", "DELETE FROM session_tags WHERE session_id = ?1",
        "DELETE FROM samples WHERE step_id IN "
        "(SELECT id FROM steps WHERE session_id = ?1)",
        "DELETE FROM steps WHERE session_id = ?1",
        "DELETE FROM reading_blocks WHERE session_id = ?1",
        "DELETE FROM fits WHERE session_id = ?1", "DELETE FROM events WHERE session_id = ?1"}) {
    Statement remove(db_, sql);
    remove.bind(1, session_id);
    remove.run();
  }
  transaction.commit();
}

}  // namespace rig::db
