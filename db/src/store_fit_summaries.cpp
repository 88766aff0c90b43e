// The fits' summaries (fit_summaries.h; schema v14).
#include "rig/db/fit_summaries.h"
#include "write_scope.h"

namespace rig::db {

void put_fit_summary(Store& store, int64_t fit_id, int version, std::span<const std::byte> bytes) {
  Database& db = store.database();
  // The central store does not carry summaries yet (central_schema.cpp, v14).
  if (db.backend() == Backend::kPostgres) return;
  WriteScope scope(db);
  auto insert_use = db.cached(
      "INSERT INTO fit_summaries (fit_id, version, summary) VALUES (?, ?, ?) "
      "ON CONFLICT (fit_id) DO UPDATE SET version = excluded.version, summary = excluded.summary");
  Statement& insert = *insert_use;
  insert.bind(1, fit_id).bind(2, static_cast<int64_t>(version)).bind_blob(3, bytes);
  insert.run();
  scope.commit();
}

std::optional<StoredFitSummary> fit_summary(const Store& store, int64_t fit_id) {
  const Database& db = store.database();
  if (db.backend() == Backend::kPostgres) return std::nullopt;
  auto query_use = db.cached("SELECT version, summary FROM fit_summaries WHERE fit_id = ?");
  Statement& query = *query_use;
  query.bind(1, fit_id);
  if (!query.step()) return std::nullopt;
  const std::span<const std::byte> bytes = query.get_blob(1);
  return StoredFitSummary{static_cast<int>(query.get_int(0)), {bytes.begin(), bytes.end()}};
}

}  // namespace rig::db
