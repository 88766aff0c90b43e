// The reference magnetometer's samples (reference_samples.h; schema v11).
#include "rig/db/reference_samples.h"
#include "write_scope.h"

namespace rig::db {

void add_reference_samples(Store& store, int64_t session_id,
                           std::span<const ReferenceSample> samples) {
  if (samples.empty()) return;
  Database& db = store.database();
  WriteScope scope(db);
  auto insert_use = db.cached(
      "INSERT INTO reference_samples (session_id, time_us, x, y, z) VALUES (?, ?, ?, ?, ?) "
      "ON CONFLICT DO NOTHING");
  Statement& insert = *insert_use;
  for (const ReferenceSample& s : samples) {
    insert.bind(1, session_id).bind(2, s.time_us);
    for (int k = 0; k < 3; ++k) {
      if (s.field_nT)
        insert.bind(3 + k, (*s.field_nT)(k));
      else
        insert.bind_null(3 + k);
    }
    insert.run();
    insert.reset();
  }
  scope.commit();
}

std::vector<ReferenceSample> reference_samples(const Store& store, int64_t session_id) {
  store.session(session_id);  // NotFound
  // The central store does not carry reference samples yet (central_schema.cpp, v11).
  if (store.database().backend() == Backend::kPostgres) return {};
  auto query_use = store.database().cached(
      "SELECT time_us, x, y, z FROM reference_samples WHERE session_id = ? ORDER BY time_us");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<ReferenceSample> out;
  while (query.step()) {
    ReferenceSample s;
    s.time_us = query.get_int(0);
    if (!query.is_null(1))
      s.field_nT = solver::Vec3(query.get_double(1), query.get_double(2), query.get_double(3));
    out.push_back(s);
  }
  return out;
}

ReferenceSummary reference_summary(const Store& store, int64_t session_id) {
  store.session(session_id);  // NotFound
  // As reference_samples: the central store has no such table yet (a pushed session is read
  // there as one that logged no reference).
  if (store.database().backend() == Backend::kPostgres) return {};
  auto query_use = store.database().cached(
      "SELECT count(x), count(*) - count(x), min(time_us), max(time_us) FROM reference_samples "
      "WHERE session_id = ?");
  Statement& query = *query_use;
  query.bind(1, session_id);
  ReferenceSummary out;
  if (query.step()) {
    out.samples = query.get_int(0);
    out.failures = query.get_int(1);
    if (!query.is_null(2)) {
      out.first_us = query.get_int(2);
      out.last_us = query.get_int(3);
    }
  }
  return out;
}

}  // namespace rig::db
