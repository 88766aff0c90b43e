// The sensor's temperature per step (issue 31), from the samples that carry one.
#include "rig/db/store.h"

namespace rig::db {

std::vector<StepTemperature> Store::step_temperatures(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached(
      "SELECT s.phase, s.label, AVG(x.temperature_c) FROM steps s JOIN samples x "
      "ON x.step_id = s.id WHERE s.session_id = ? AND x.temperature_c IS NOT NULL "
      "GROUP BY s.id ORDER BY s.idx, s.id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<StepTemperature> out;
  while (query.step()) out.push_back({query.get_text(0), query.get_text(1), query.get_double(2)});
  return out;
}

}  // namespace rig::db
