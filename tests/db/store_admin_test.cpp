// Session administration in the store (issue 14, store_admin.cpp): finding sessions a page at a
// time, tags, notes, the sensor serial, deleting a session in one transaction, and schema v6
// (session_tags) applied to a database that schema v5 wrote.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rig/db/csv_import.h"
#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using solver::Vec3;
using testing::TempDir;

int64_t count(const Store& store, const std::string& sql, int64_t id) {
  Statement query(const_cast<Store&>(store).database(), sql);
  query.bind(1, id);
  query.step();
  return query.get_int(0);
}

// A session with `pairs` completed reference/carrier pairs, each step with two samples.
int64_t session_with_steps(Store& store, NewSession info, int pairs) {
  info.source = info.source.empty() ? "run" : info.source;
  info.tool_version = "test";
  const int64_t id = store.create_session(info);
  const Sample samples[] = {{0.0, Vec3(1, 2, 3), {}}, {0.1, Vec3(1, 2, 3), {}}};
  for (int i = 0; i < pairs; ++i) {
    for (const auto phase : {kReferencePhase, kCarrierPhase}) {
      Step step{.phase = std::string(phase),
                .index = 2 * i + (phase == kCarrierPhase),
                .label = "a" + std::to_string(i)};
      step.status = StepStatus::kCompleted;
      step.mean_nT = Vec3(1000 + i, 2, 3);
      store.add_step(id, step, samples);
    }
  }
  return id;
}

std::vector<int64_t> ids(const SessionSearch& found) {
  std::vector<int64_t> out;
  for (const auto& s : found.sessions) out.push_back(s.id);
  return out;
}

const char* kPaperProcedure = "# the paper's 8 + 5\nname = \"paper\"\n[sampling]\nsamples = 5\n";
const char* kSphereProcedure = "name=\"sphere24\"  # comment\n[[phase]]\nname = \"reference\"\n";

TEST(ProcedureName, IsTheTopLevelNameKeyAndNotAPhasesName) {
  EXPECT_EQ(procedure_name(kPaperProcedure), "paper");
  EXPECT_EQ(procedure_name(kSphereProcedure), "sphere24");
  EXPECT_EQ(procedure_name("[[phase]]\nname = \"reference\"\n"), "");
  EXPECT_EQ(procedure_name("named = \"x\"\nname = \"y\""), "y");
  EXPECT_EQ(procedure_name(""), "");
}

TEST(FindSessions, FiltersBySensorStatusProcedureTagAndDateAndPagesNewestFirst) {
  TempDir dir;
  Store store(dir.db());
  std::vector<int64_t> made;
  for (int i = 0; i < 7; ++i) {
    NewSession info;
    info.sensor = i % 2 ? "MAG-" + std::to_string(100 + i) : "FLUX-" + std::to_string(i);
    info.procedure = i < 3 ? kPaperProcedure : kSphereProcedure;
    made.push_back(session_with_steps(store, info, 1));
  }
  store.set_session_status(made[1], SessionStatus::kCompleted);
  store.set_session_status(made[3], SessionStatus::kCompleted);
  store.add_tags(made[3], std::vector<std::string>{"golden"}, "t");
  store.add_tags(made[5], std::vector<std::string>{"golden", "rework"}, "t");

  const SessionSearch all = store.find_sessions({}, 0, 3);
  EXPECT_EQ(all.total, 7);
  EXPECT_EQ(ids(all), (std::vector<int64_t>{made[6], made[5], made[4]}));
  EXPECT_EQ(ids(store.find_sessions({}, 6, 3)), (std::vector<int64_t>{made[0]}));
  EXPECT_TRUE(store.find_sessions({}, 7, 3).sessions.empty());

  EXPECT_EQ(ids(store.find_sessions({.sensor = "MAG-"}, 0, 10)),
            (std::vector<int64_t>{made[5], made[3], made[1]}));
  EXPECT_EQ(ids(store.find_sessions({.status = SessionStatus::kCompleted}, 0, 10)),
            (std::vector<int64_t>{made[3], made[1]}));
  const SessionSearch paper = store.find_sessions({.procedure = "paper"}, 1, 1);
  EXPECT_EQ(paper.total, 3);
  EXPECT_EQ(ids(paper), (std::vector<int64_t>{made[1]}));
  EXPECT_EQ(ids(store.find_sessions({.sensor = "MAG-", .procedure = "sphere24"}, 0, 10)),
            (std::vector<int64_t>{made[5], made[3]}));
  EXPECT_EQ(ids(store.find_sessions({.tag = "golden"}, 0, 10)),
            (std::vector<int64_t>{made[5], made[3]}));
  EXPECT_EQ(store.find_sessions({.tag = "gold"}, 0, 10).total, 0);

  const std::string created = store.session(made[0]).created;  // today, UTC
  const std::string today = created.substr(0, 10);
  EXPECT_EQ(store.find_sessions({.created_from = today}, 0, 10).total, 7);
  EXPECT_EQ(store.find_sessions({.created_to = today}, 0, 10).total, 0);
  EXPECT_EQ(store.find_sessions({.created_from = "2999-01-01"}, 0, 10).total, 0);
}

TEST(Tags, AreAddedOnceRemovedAndRecordedAsEvents) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = session_with_steps(store, {}, 1);
  const std::vector<std::string> first{"rework", "golden", "rework"};
  EXPECT_EQ(store.add_tags(id, first, "ann"), (std::vector<std::string>{"golden", "rework"}));
  EXPECT_EQ(store.add_tags(id, std::vector<std::string>{"golden"}, "ann").size(), 2u);
  EXPECT_EQ(store.remove_tags(id, std::vector<std::string>{"rework", "never"}, "bob"),
            (std::vector<std::string>{"golden"}));
  const auto events = store.events(id);
  ASSERT_EQ(events.size(), 2u);  // the second add changed nothing and says nothing
  EXPECT_EQ(events[0].kind, "tagged");
  EXPECT_EQ(events[0].message, "'rework', 'golden' by ann");
  EXPECT_EQ(events[1].kind, "untagged");
  EXPECT_EQ(events[1].message, "'rework' by bob");
  EXPECT_THROW(store.tags(id + 1), NotFound);
  EXPECT_THROW(store.add_tags(id + 1, first, "ann"), NotFound);
}

TEST(Tags, ThatAreEmptyTooLongPaddedOrNotTextAreRefusedBeforeAnyIsWritten) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = session_with_steps(store, {}, 1);
  for (const std::string& bad : {std::string(""), std::string(65, 'x'), std::string(" lead"),
                                 std::string("trail "), std::string("a\nb"), std::string("\xff")}) {
    const std::vector<std::string> tags{"fine", bad};
    EXPECT_THROW(store.add_tags(id, tags, "t"), std::invalid_argument) << bad;
  }
  EXPECT_TRUE(store.tags(id).empty());
  EXPECT_TRUE(store.events(id).empty());
}

TEST(SessionNotesAndSensor, AreReplacedWithTheOldValueKeptInAnEvent) {
  TempDir dir;
  Store store(dir.db());
  NewSession info;
  info.sensor = "MAG-1";
  const int64_t id = session_with_steps(store, info, 1);
  store.set_notes(id, "carrier bolted\non the left", "ann");
  store.set_sensor(id, "MAG-7", "ann");
  EXPECT_EQ(store.session(id).notes, "carrier bolted\non the left");
  EXPECT_EQ(store.session(id).sensor, "MAG-7");
  store.set_notes(id, "", "bob");
  EXPECT_FALSE(store.session(id).notes);
  const auto events = store.events(id);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[1].message, "sensor corrected from 'MAG-1' to 'MAG-7' by ann");
  EXPECT_EQ(events[2].message, "notes set by bob (before: 'carrier bolted\non the left')");
  EXPECT_THROW(store.set_sensor(id, "MAG\n8", "x"), std::invalid_argument);
  EXPECT_THROW(store.set_notes(id, "\xc3", "x"), std::invalid_argument);
  EXPECT_THROW(store.set_notes(id + 1, "x", "x"), NotFound);
  EXPECT_EQ(store.session(id).sensor, "MAG-7");
}

TEST(DeleteSession, RemovesTheSessionAndAllOfItAndNothingOfAnother) {
  TempDir dir;
  Store store(dir.db());
  const int64_t gone = session_with_steps(store, {}, 50);
  const int64_t kept = session_with_steps(store, {}, 3);
  for (const int64_t id : {gone, kept}) {
    store.add_tags(id, std::vector<std::string>{"t"}, "t");
    store.add_event(id, "note", "x");
  }
  store.delete_session(gone);
  EXPECT_THROW(store.session(gone), NotFound);
  for (const char* sql : {"SELECT count(*) FROM steps WHERE session_id = ?",
                          "SELECT count(*) FROM events WHERE session_id = ?",
                          "SELECT count(*) FROM session_tags WHERE session_id = ?",
                          "SELECT count(*) FROM fits WHERE session_id = ?",
                          "SELECT count(*) FROM samples JOIN steps ON steps.id = samples.step_id "
                          "WHERE steps.session_id = ?"})
    EXPECT_EQ(count(store, sql, gone), 0) << sql;
  EXPECT_EQ(count(store, "SELECT count(*) FROM samples WHERE ?1 = ?1", 0), 12);  // kept: 6 steps
  const SessionRecord other = store.session(kept);
  EXPECT_EQ(other.steps, 6);
  EXPECT_EQ(other.readings, 3);
  EXPECT_EQ(store.tags(kept), std::vector<std::string>{"t"});
  EXPECT_THROW(store.delete_session(gone), NotFound);
}

TEST(DeleteSession, IsRefusedWhileARunHoldsTheSessionAndChangesNothing) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = session_with_steps(store, {}, 2);
  store.acquire_lease({id, "bench-1", 4242, "boot:1", "", ""}, {});
  EXPECT_THROW(store.delete_session(id), LeaseHeld);
  EXPECT_EQ(store.session(id).steps, 4);
  store.release_lease(id, 4242);
  store.delete_session(id);
  EXPECT_THROW(store.session(id), NotFound);
}

// ---- A database made by schema v5 (tests/data/schema-v5, written by rig at 97bbee9) ----
// It is migrated through v6 (reading blocks) to v7: session_tags applies to what v6 leaves.

TEST(SchemaV5Database, GetsSessionTagsThroughV6AndKeepsItsSessionsAndFits) {
  TempDir dir;
  const auto fixture = std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v5";
  std::filesystem::copy_file(fixture / "v5.db", dir.db());
  {
    sqlite3* raw = nullptr;  // as it is: rig's own open would migrate it, or refuse to read it
    ASSERT_EQ(sqlite3_open_v2(dir.db().c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* version = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(raw, "PRAGMA user_version", -1, &version, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(version), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(version, 0), 5);
    sqlite3_finalize(version);
    sqlite3_close(raw);
  }
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  const SessionSearch all = store.find_sessions({}, 0, 10);
  ASSERT_EQ(all.total, 2);
  const SessionRecord first = store.session(1);
  EXPECT_EQ(first.sensor, "FVM-400");
  EXPECT_EQ(first.notes, "schema v5 fixture");
  EXPECT_EQ(first.readings, 8);
  EXPECT_EQ(store.fit(1).result.readings.size(), 8u);
  EXPECT_TRUE(store.tags(1).empty());
  EXPECT_EQ(store.add_tags(1, std::vector<std::string>{"paper"}, "t"),
            std::vector<std::string>{"paper"});
  EXPECT_EQ(ids(store.find_sessions({.tag = "paper"}, 0, 10)), std::vector<int64_t>{1});
  EXPECT_EQ(ids(store.find_sessions({.procedure = "paper"}, 0, 10)), std::vector<int64_t>{2});
  store.delete_session(2);  // the run: steps, samples, events, a fit
  EXPECT_EQ(store.find_sessions({}, 0, 10).total, 1);
}

// ---- A database made by schema v8 (tests/data/schema-v8, written by rig at b1bb6b6) ----
// v9 gives reading blocks their encoding: the blocks v8 wrote are 'f64' and read as they did.

TEST(SchemaV8Database, KeepsItsReadingBlocksAsDoublesAndReadsThemBitForBit) {
  TempDir dir;
  const auto fixture = std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v8";
  std::filesystem::copy_file(fixture / "v8.db", dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_EQ(
      count(store, "SELECT count(*) FROM reading_blocks WHERE encoding = 'f64' AND session_id <= ?",
            2),
      4);
  const ParsedCsv paper =
      parse_reading_csv(std::filesystem::path(RIG_TEST_DATA_DIR) / "paper-table1.csv");
  const ParsedCsv seeded = parse_reading_csv(fixture / "readings-2500.csv");
  for (const auto& [id, parsed] : {std::pair{1, &paper}, std::pair{2, &seeded}}) {
    const auto pairs = store.reading_pairs(id);
    ASSERT_EQ(pairs.size(), parsed->pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto& want = parsed->pairs[i];
      EXPECT_EQ(pairs[i].label, want.label);
      EXPECT_EQ(pairs[i].attitude, want.attitude);
      EXPECT_EQ(*pairs[i].reference_nT, *want.reference_nT) << want.label;
      EXPECT_EQ(pairs[i].measured_nT, want.measured_nT) << want.label;
    }
    EXPECT_EQ(store.fit(id).result.readings.size(), pairs.size());
  }
  // A rig's file holds doubles only: the documented layout, for Python and numpy.
  EXPECT_THROW(store.database().execute("UPDATE reading_blocks SET encoding = 'decimal'"), Error);
  // A new import beside them reads as 'f64' too.
  const auto added = import_csv(store, fixture / "readings-2500.csv", {.tool_version = "t"});
  EXPECT_EQ(count(store,
                  "SELECT count(*) FROM reading_blocks WHERE session_id = ? "
                  "AND encoding = 'f64'",
                  added.session_id),
            3);
}

// v10 makes the sessions table again with AUTOINCREMENT (issue 24): every session, its counts
// and what points at it are kept, foreign keys hold, and a deleted session's id is not given
// to the next one.
TEST(SchemaV8Database, MigratesToSessionIdsThatAreNeverGivenAgain) {
  TempDir dir;
  const auto fixture = std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v8";
  std::filesystem::copy_file(fixture / "v8.db", dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_EQ(count(store,
                  "SELECT count(*) FROM sqlite_schema WHERE name = 'sessions' AND ? "
                  "AND sql LIKE '%id %INTEGER PRIMARY KEY AUTOINCREMENT%'",
                  1),
            1);
  EXPECT_EQ(count(store, "SELECT count(*) FROM sqlite_schema WHERE name = 'sessions_v10' AND ?", 1),
            0);
  EXPECT_EQ(count(store, "SELECT seq FROM sqlite_sequence WHERE name = 'sessions' AND ?", 1), 2);
  EXPECT_EQ(count(store, "SELECT count(*) FROM pragma_foreign_key_check WHERE ?", 1), 0);
  EXPECT_EQ(count(store, "SELECT foreign_keys FROM pragma_foreign_keys WHERE ?", 1), 1);
  EXPECT_EQ(store.session(1).notes, "schema v8 fixture");
  EXPECT_EQ(store.session(1).readings, 8);
  EXPECT_EQ(store.session(2).readings, 2500);
  EXPECT_EQ(store.fit(2).result.readings.size(), 2500u);
  // Foreign keys hold on the new table: a fit of no session is refused.
  EXPECT_THROW(store.database().execute("UPDATE fits SET session_id = 99"), Error);
  store.delete_session(2);
  NewSession info;
  info.source = "import";
  info.tool_version = "t";
  EXPECT_EQ(store.create_session(info), 3);
  // The session counts' triggers and view answer to the new table.
  EXPECT_EQ(count(store, "SELECT step_count FROM session_counts WHERE session_id = ?", 1), 16);
}

}  // namespace
}  // namespace rig::db
