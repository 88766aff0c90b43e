// A session's pairs as columns (Store::reading_columns), for the fit of a large session.
#include <limits>

#include "rig/db/store.h"

namespace rig::db {

solver::ReadingColumns Store::reading_columns(int64_t session_id, bool include_unstable,
                                              PairSource* source) const {
  require_session(session_id);
  if (!has_reading_blocks(session_id)) {  // a run's steps: the pairing view's rows
    return solver::ReadingColumns(
        pairs_up_to(session_id, include_unstable, std::numeric_limits<int64_t>::max(), source));
  }
  // Imported: no unstable steps, no steps added later (as pairs_up_to). One block of pairs at
  // a time, appended to the columns.
  solver::ReadingColumns columns;
  columns.reserve(static_cast<std::size_t>(session(session_id).readings));  // the kept count
  std::vector<solver::ReadingPair> block;
  visit_reading_blocks(session_id, 0, std::nullopt, &block, [&](int64_t) {
    for (const solver::ReadingPair& pair : block) columns.push_back(pair);
    block.clear();
    return true;  // every block: the fit reads the whole session
  });
  if (source) *source = {include_unstable, 0, columns.size()};
  return columns;
}

}  // namespace rig::db
