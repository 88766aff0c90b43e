// Samples set aside at a step (set_aside_blocks.h; schema v13).
#include "rig/db/set_aside_blocks.h"
#include "write_scope.h"

namespace rig::db {

int64_t add_set_aside_block(Store& store, int64_t session_id, const SetAsideBlock& block,
                            std::span<const Sample> samples) {
  Database& db = store.database();
  WriteScope scope(db);
  store.session(session_id);  // NotFound
  auto insert_use = db.cached(
      "INSERT INTO set_aside_blocks (session_id, phase, label, attempt, reason, taken) "
      "VALUES (?, ?, ?, ?, ?, ?) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, session_id)
      .bind(2, block.phase)
      .bind(3, block.label)
      .bind(4, static_cast<int64_t>(block.attempt))
      .bind(5, block.reason)
      .bind(6, block.taken);
  insert.step();
  const int64_t block_id = insert.get_int(0);
  insert.reset();
  auto sample_use = db.cached(
      "INSERT INTO set_aside_samples (block_id, t_s, x_nt, y_nt, z_nt, temperature_c) "
      "VALUES (?, ?, ?, ?, ?, ?)");
  Statement& sample = *sample_use;
  for (const Sample& s : samples) {
    sample.bind(1, block_id)
        .bind(2, s.t_s)
        .bind(3, s.field_nT.x())
        .bind(4, s.field_nT.y())
        .bind(5, s.field_nT.z())
        .bind(6, s.temperature_C);
    sample.run();
  }
  scope.commit();
  return block_id;
}

std::vector<SetAsideRecord> set_aside_blocks(const Store& store, int64_t session_id) {
  store.session(session_id);  // NotFound
  // The central store does not carry set-aside blocks yet (central_schema.cpp, v13).
  if (store.database().backend() == Backend::kPostgres) return {};
  auto query_use = store.database().cached(
      "SELECT b.id, b.phase, b.label, b.attempt, b.reason, b.taken, "
      "(SELECT count(*) FROM set_aside_samples s WHERE s.block_id = b.id) "
      "FROM set_aside_blocks b WHERE b.session_id = ? ORDER BY b.id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<SetAsideRecord> out;
  while (query.step()) {
    SetAsideRecord r;
    r.id = query.get_int(0);
    r.block = {query.get_text(1), query.get_text(2), static_cast<int>(query.get_int(3)),
               query.get_text(4), query.get_text(5)};
    r.samples = query.get_int(6);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<Sample> set_aside_samples(const Store& store, int64_t block_id) {
  auto query_use = store.database().cached(
      "SELECT t_s, x_nt, y_nt, z_nt, temperature_c FROM set_aside_samples "
      "WHERE block_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, block_id);
  std::vector<Sample> out;
  while (query.step()) {
    out.push_back({query.get_double(0),
                   solver::Vec3(query.get_double(1), query.get_double(2), query.get_double(3)),
                   query.get_optional_double(4)});
  }
  return out;
}

}  // namespace rig::db
