// Finding sessions and managing them (issue 14): what `rig sessions` filters, `rig tag`,
// `rig note`, `rig sensor` and `rig delete` do, and what `rig serve` offers in its pages. The
// front ends parse and render; the rules (a deletion needs a confirmation, a filter's values
// are checked) are here, once.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/review/sessions.h"
#include "rig/db/store.h"

namespace rig::app {

// Filters as the user gives them (command-line options, a page's query string); unset: any.
struct SessionFilter {
  std::optional<std::string> sensor;     // a part of the serial
  std::optional<std::string> status;     // created, running, completed, interrupted, failed
  std::optional<std::string> procedure;  // the procedure's name (paper, sphere24, ...)
  std::optional<std::string> tag;
  std::optional<std::string> from_date;  // YYYY-MM-DD (UTC), inclusive
  std::optional<std::string> to_date;    // YYYY-MM-DD (UTC), inclusive
};

struct SessionPageRequest {
  int64_t offset = 0;
  int64_t limit = 50;
};
inline constexpr int64_t kMaxSessionPage = 1000;

struct SessionList {
  SessionFilter filter;
  SessionPageRequest page;
  int64_t total = 0;                     // sessions that match, over all pages
  std::vector<SessionSummary> sessions;  // newest first
};

// Throws std::invalid_argument naming the field for an unknown status, a date that is not
// YYYY-MM-DD, or a page beyond [0, kMaxSessionPage].
SessionList find_sessions(const db::Store& store, const SessionFilter& filter,
                          const SessionPageRequest& page);
// {"sessions": [session_json...], "total", "offset", "limit"}: `rig sessions --json` and
// GET /api/sessions.
nlohmann::json session_list_json(const SessionList& list);

std::vector<std::string> add_tags(db::Store& store, int64_t session_id,
                                  const std::vector<std::string>& tags, const std::string& by);
std::vector<std::string> remove_tags(db::Store& store, int64_t session_id,
                                     const std::vector<std::string>& tags, const std::string& by);
void set_notes(db::Store& store, int64_t session_id, const std::string& notes,
               const std::string& by);
void correct_sensor(db::Store& store, int64_t session_id, const std::string& sensor,
                    const std::string& by);

// Deletes the session and all of it in one transaction. Nothing is deleted unless `confirmed`
// (rig delete --yes, the page's confirmation box): std::invalid_argument saying how. Returns
// the session as it was.
db::SessionRecord delete_session(db::Store& store, int64_t session_id, bool confirmed);

}  // namespace rig::app
