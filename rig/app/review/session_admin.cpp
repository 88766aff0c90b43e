#include "rig/app/review/session_admin.h"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/app/common/text_escape.h"

namespace rig::app {

namespace {

// "2026-12-16" -> that day; std::invalid_argument naming `field` for anything else.
std::chrono::year_month_day parse_date(const std::string& field, const std::string& text) {
  int y = 0;
  unsigned m = 0, d = 0;
  char tail = 0;
  const bool shaped = text.size() == 10 && text[4] == '-' && text[7] == '-' &&
                      std::sscanf(text.c_str(), "%4d-%2u-%2u%c", &y, &m, &d, &tail) == 3;
  const std::chrono::year_month_day day{std::chrono::year(y), std::chrono::month(m),
                                        std::chrono::day(d)};
  if (!shaped || !day.ok())
    throw std::invalid_argument(field + ": '" + text + "' is not a date YYYY-MM-DD");
  return day;
}

std::string date_text(const std::chrono::year_month_day& day) {
  char text[32];
  std::snprintf(text, sizeof text, "%04d-%02u-%02u", static_cast<int>(day.year()),
                static_cast<unsigned>(day.month()), static_cast<unsigned>(day.day()));
  return text;
}

db::SessionQuery to_query(const SessionFilter& f) {
  db::SessionQuery q;
  const auto given = [](const std::optional<std::string>& v) { return v && !v->empty(); };
  if (given(f.sensor)) q.sensor = f.sensor;
  if (given(f.procedure)) q.procedure = f.procedure;
  if (given(f.tag)) q.tag = f.tag;
  if (given(f.status)) {
    try {
      q.status = db::session_status_from_string(*f.status);
    } catch (const db::Error&) {
      throw std::invalid_argument("status: '" + *f.status +
                                  "' is not one of created, running, completed, interrupted, "
                                  "failed");
    }
  }
  if (given(f.from_date)) q.created_from = date_text(parse_date("from", *f.from_date));
  if (given(f.to_date)) {
    // Inclusive of the day given: created before the next day began.
    const auto day = std::chrono::sys_days(parse_date("to", *f.to_date)) + std::chrono::days(1);
    q.created_to = date_text(std::chrono::year_month_day(day));
  }
  return q;
}

}  // namespace

SessionList find_sessions(const db::Store& store, const SessionFilter& filter,
                          const SessionPageRequest& page) {
  if (page.offset < 0) throw std::invalid_argument("offset: must be >= 0");
  if (page.limit < 0 || page.limit > kMaxSessionPage)
    throw std::invalid_argument("limit: must be between 0 and " + std::to_string(kMaxSessionPage));
  const db::SessionSearch found = store.find_sessions(to_query(filter), page.offset, page.limit);
  SessionList list{filter, page, found.total, {}};
  for (const auto& record : found.sessions) list.sessions.push_back(session_summary(store, record));
  return list;
}

nlohmann::json session_list_json(const SessionList& list) {
  nlohmann::json sessions = nlohmann::json::array();
  for (const auto& s : list.sessions) sessions.push_back(session_json(s));
  return {{"sessions", sessions},
          {"total", list.total},
          {"offset", list.page.offset},
          {"limit", list.page.limit}};
}

std::vector<std::string> add_tags(db::Store& store, int64_t session_id,
                                  const std::vector<std::string>& tags, const std::string& by) {
  if (tags.empty()) throw std::invalid_argument("no tag given");
  return store.add_tags(session_id, tags, by);
}

std::vector<std::string> remove_tags(db::Store& store, int64_t session_id,
                                     const std::vector<std::string>& tags, const std::string& by) {
  if (tags.empty()) throw std::invalid_argument("no tag given");
  return store.remove_tags(session_id, tags, by);
}

void set_notes(db::Store& store, int64_t session_id, const std::string& notes,
               const std::string& by) {
  store.set_notes(session_id, notes, by);
}

void correct_sensor(db::Store& store, int64_t session_id, const std::string& sensor,
                    const std::string& by) {
  store.set_sensor(session_id, sensor, by);
}

db::SessionRecord delete_session(db::Store& store, int64_t session_id, bool confirmed) {
  db::SessionRecord record = store.session(session_id);  // NotFound first: a typo says so
  if (!confirmed)
    throw std::invalid_argument(
        "session " + std::to_string(session_id) + " (" + counted(record.steps, "step") +
        (record.latest_fit ? ", fits" : "") +
        ") is not deleted without a confirmation (rig delete --yes; on the page, the "
        "confirmation box)");
  store.delete_session(session_id);
  return record;
}

}  // namespace rig::app
