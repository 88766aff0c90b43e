// `rig push` (issue 16): a rig's finished sessions into the lab's central PostgreSQL store.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/db/push.h"

namespace rig::app {

struct PushRequest {
  std::filesystem::path database;  // the rig's SQLite file
  std::string central;             // postgresql://...
  std::vector<int64_t> sessions;   // empty: every finished session
};

struct SkippedSession {
  int64_t id = 0;
  std::string reason;
};

struct PushReport {
  std::string central;  // the URL, its password hidden
  std::vector<db::PushResult> pushed;
  std::vector<SkippedSession> skipped;  // not finished, when all were asked for
};

// Each session in its own central transaction, in id order. Throws std::invalid_argument for a
// central location that is no postgresql:// URL, a local one that is, and (when named) a
// session that is not finished; db::Error when the server fails, after the sessions before it
// were pushed (they are in `pushed` of the exception's report, which is not returned: push
// again, which skips what arrived).
PushReport push_sessions(const PushRequest& request);

nlohmann::json push_report_json(const PushReport& report);

}  // namespace rig::app
