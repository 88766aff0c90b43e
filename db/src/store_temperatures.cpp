// The sensor's temperature per step (issue 31), from the samples that carry one, and the
// chamber's (schema v15).
#include "rig/db/store.h"

namespace rig::db {

std::vector<StepTemperature> Store::step_temperatures(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached(
      "SELECT s.phase, s.label, AVG(x.temperature_c), c.air_c FROM steps s JOIN samples x "
      "ON x.step_id = s.id LEFT JOIN step_chamber c ON c.step_id = s.id "
      "WHERE s.session_id = ? AND x.temperature_c IS NOT NULL "
      "GROUP BY s.id ORDER BY s.idx, s.id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<StepTemperature> out;
  while (query.step())
    out.push_back(
        {query.get_text(0), query.get_text(1), query.get_double(2), query.get_optional_double(3)});
  return out;
}

bool Store::has_chamber_temperatures(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached(
      "SELECT EXISTS (SELECT 1 FROM step_chamber c JOIN steps s ON s.id = c.step_id "
      "WHERE s.session_id = ?)");
  Statement& query = *query_use;
  query.bind(1, session_id);
  query.step();
  const bool any = query.get_int(0) != 0;
  query.reset();
  return any;
}

}  // namespace rig::db
