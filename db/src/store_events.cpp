// The store's events (store.cpp): what happened to a session, in order.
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
void Store::add_event(int64_t session_id, std::string_view kind, std::string_view message) {
  WriteScope scope(db_);
  require_session(session_id);
  auto insert_use =
      db_.cached("INSERT INTO events (session_id, time, kind, message) VALUES (?, ?, ?, ?)");
  Statement& insert = *insert_use;
  insert.bind(1, session_id).bind(2, utc_now_iso8601()).bind(3, kind).bind(4, message);
  insert.run();
  scope.commit();
}

std::vector<EventRecord> Store::events(int64_t session_id) const {
  require_session(session_id);
  auto query_use =
      db_.cached("SELECT id, time, kind, message FROM events WHERE session_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<EventRecord> records;
  while (query.step()) {
    records.push_back({query.get_int(0), query.get_text(1), query.get_text(2), query.get_text(3)});
  }
  return records;
}

}  // namespace rig::db
