#include "rig/db/database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>

#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

std::string pragma_text(const Database& db, std::string_view sql) {
  Statement query(db, sql);
  EXPECT_TRUE(query.step());
  return query.get_text(0);
}

int64_t count(const Database& db, std::string_view table) {
  Statement query(db, "SELECT count(*) FROM " + std::string(table));
  query.step();
  return query.get_int(0);
}

TEST(Database, FreshFileGetsCurrentSchemaWalAndForeignKeys) {
  TempDir dir;
  Database db(dir.db());
  EXPECT_EQ(db.schema_version(), 15);
  EXPECT_EQ(pragma_text(db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(pragma_text(db, "PRAGMA foreign_keys"), "1");
  EXPECT_GE(std::stoi(pragma_text(db, "PRAGMA busy_timeout")), 1000);
  for (const char* table : {"sessions", "steps", "samples", "fits", "events", "run_leases"}) {
    EXPECT_EQ(count(db, table), 0) << table;
  }
}

TEST(Database, ReopeningIsIdempotent) {
  TempDir dir;
  int64_t id = 0;
  {
    Store store(dir.db());
    id = store.create_session({.source = "run", .tool_version = "test"});
  }
  Database again(dir.db());
  EXPECT_EQ(again.schema_version(), 15);
  EXPECT_EQ(count(again, "sessions"), 1);
  Store third(dir.db());
  EXPECT_EQ(third.session(id).source, "run");
}

TEST(Database, NewerSchemaIsRefused) {
  TempDir dir;
  {
    Database db(dir.db());
    db.execute("PRAGMA user_version = 99");
  }
  try {
    Database db(dir.db());
    FAIL() << "opened a database newer than the code";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("schema version 99"), std::string::npos) << what;
    EXPECT_NE(what.find("newer"), std::string::npos) << what;
    EXPECT_NE(what.find(dir.db().string()), std::string::npos) << what;
  }
  EXPECT_THROW(Database(dir.db(), Database::Mode::kReadOnly), Error);
}

TEST(Database, ReadOnlyOpenOfOldSchemaAsksForReadWriteOpen) {
  TempDir dir;
  dir.write("rig.db", "");  // version 0 without tables: what the first migration starts from
  try {
    Database db(dir.db(), Database::Mode::kReadOnly);
    FAIL() << "read-only open migrated or accepted an old schema";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("open it read-write once"), std::string::npos) << e.what();
  }
}

TEST(Database, ReadOnlyOpenOfCurrentSchemaReadsButDoesNotWrite) {
  TempDir dir;
  {
    Store store(dir.db());
    store.create_session({.source = "run", .tool_version = "t"});
  }
  Store reader(dir.db(), Database::Mode::kReadOnly);
  EXPECT_EQ(reader.sessions().size(), 1u);
  EXPECT_THROW(reader.create_session({.source = "run", .tool_version = "t"}), Error);
}

TEST(Database, ReadOnlyOpenOfMissingFileFailsAndCreatesNothing) {
  TempDir dir;
  EXPECT_THROW(Database(dir.db(), Database::Mode::kReadOnly), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.db()));
}

TEST(Database, AFileThatIsNoDatabaseIsAnErrorNamingIt) {
  TempDir dir;
  const auto file = dir.write("readings.csv", "label,set,phi_deg\nthis is not SQLite at all\n");
  try {
    Database db(file);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(Statement, PrepareErrorCarriesTheSql) {
  TempDir dir;
  Database db(dir.db());
  try {
    Statement bad(db, "SELEC nothing FROM nowhere");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SELEC nothing FROM nowhere"), std::string::npos)
        << e.what();
    EXPECT_NE(e.code(), 0);
  }
}

TEST(Statement, StepErrorCarriesTheSqlAndCode) {
  TempDir dir;
  Database db(dir.db());
  Statement insert(db,
                   "INSERT INTO sessions (created, updated, source, tool_version) "
                   "VALUES ('x', 'x', 'bogus', 'v')");
  try {
    insert.run();
    FAIL() << "CHECK (source IN ...) did not fire";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("INSERT INTO sessions"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CHECK"), std::string::npos) << e.what();
    EXPECT_EQ(e.code() & 0xff, 19);  // SQLITE_CONSTRAINT
  }
}

TEST(Statement, RefusesASecondStatementAfterSemicolon) {
  TempDir dir;
  Database db(dir.db());
  EXPECT_THROW(Statement(db, "SELECT 1; SELECT 2"), Error);
  EXPECT_NO_THROW(Statement(db, "SELECT 1;  "));
}

TEST(Statement, BindsAndReadsEveryType) {
  TempDir dir;
  Database db(dir.db());
  Statement query(db, "SELECT ?, ?, ?, ?");
  query.bind(1, int64_t{1} << 40).bind(2, 0.1).bind(3, "text").bind(4, std::optional<int>{});
  ASSERT_TRUE(query.step());
  EXPECT_EQ(query.get_int(0), int64_t{1} << 40);
  EXPECT_EQ(query.get_double(1), 0.1);
  EXPECT_EQ(query.get_text(2), "text");
  EXPECT_TRUE(query.is_null(3));
  EXPECT_EQ(query.get_optional_text(3), std::nullopt);
  EXPECT_EQ(query.get_optional_int(0), int64_t{1} << 40);
  EXPECT_FALSE(query.step());
}

TEST(Transaction, RollsBackUnlessCommitted) {
  TempDir dir;
  Store store(dir.db());
  try {
    Transaction transaction(store.database());
    const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
    store.add_step(id, {.phase = "reference", .label = "a"});
    store.add_event(id, "note", "in the transaction");
    throw std::runtime_error("boom");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(store.sessions().empty());
  EXPECT_EQ(count(store.database(), "steps"), 0);
  EXPECT_EQ(count(store.database(), "events"), 0);

  {
    Transaction transaction(store.database());
    store.create_session({.source = "run", .tool_version = "t"});
    transaction.commit();
  }
  EXPECT_EQ(store.sessions().size(), 1u);
}

TEST(Transaction, AnotherConnectionReadsWhileAWriterHoldsItsTransaction) {
  TempDir dir;
  Store writer(dir.db());
  const int64_t first = writer.create_session({.source = "run", .tool_version = "t"});
  Store reader(dir.db(), Database::Mode::kReadOnly);
  Store other_writer(dir.db());
  {
    Transaction transaction(writer.database());
    writer.add_step(first, {.phase = "reference", .label = "a"});
    writer.create_session({.source = "run", .tool_version = "t"});
    // WAL: readers see the last committed state and are not blocked by the open write.
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(reader.sessions().size(), 1u);
    EXPECT_EQ(other_writer.sessions().size(), 1u);
    EXPECT_TRUE(reader.steps(first).empty());
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    transaction.commit();
  }
  EXPECT_EQ(reader.sessions().size(), 2u);
  EXPECT_EQ(reader.steps(first).size(), 1u);
}

// The DatabaseRefused message of opening `path`, "" when it opened.
std::string refusal(const std::filesystem::path& path,
                    Database::Mode mode = Database::Mode::kReadWrite) {
  try {
    Database db(path, mode);
  } catch (const DatabaseRefused& e) {
    return e.what();
  }
  return "";
}

// Read with SQLite itself: a Database refuses these files.
std::string journal_mode(const std::filesystem::path& path) {
  sqlite3* raw = nullptr;
  std::string mode;
  if (sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_exec(
        raw, "PRAGMA journal_mode",
        [](void* out, int, char** values, char**) {
          *static_cast<std::string*>(out) = values[0] ? values[0] : "";
          return 0;
        },
        &mode, nullptr);
  }
  sqlite3_close(raw);
  return mode;
}

// Issue 10: '' and ':memory:' ran a whole calibration and kept nothing.
TEST(Database, RefusesNamesThatKeepNothing) {
  EXPECT_NE(refusal("").find("no database file"), std::string::npos);
  EXPECT_NE(refusal(":memory:").find("not a file"), std::string::npos);
  EXPECT_NE(refusal("file:x.db?mode=memory").find("not a file"), std::string::npos);
}

TEST(Database, RefusesADirectoryAndAFifoWithoutBlocking) {
  TempDir dir;
  EXPECT_NE(refusal(dir.path()).find("is a directory"), std::string::npos);
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(refusal(fifo).find("not a regular file"), std::string::npos);
}

TEST(Database, ATextFileIsRefusedAsNoDatabaseAndLeftUnchanged) {
  TempDir dir;
  const std::string text = "label,set,phi_deg\nthis is not SQLite at all\n";
  const auto file = dir.write("readings.csv", text);
  EXPECT_NE(refusal(file).find("is not an SQLite database"), std::string::npos);
  std::ifstream in(file, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), text);
}

// Issue 10: another program's database silently got rig's tables, and was switched to WAL.
TEST(Database, AnotherProgramsDatabaseIsRefusedAndLeftInItsJournalMode) {
  TempDir dir;
  const auto file = dir.path() / "other.sqlite";
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE contacts (name TEXT)", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  const std::string message = refusal(file);
  EXPECT_NE(message.find("another program's"), std::string::npos) << message;
  EXPECT_NE(message.find("contacts"), std::string::npos) << message;
  EXPECT_EQ(journal_mode(file), "delete");
}

// Issue 10: a negative user_version indexed the migrations out of bounds (UBSan), then re-ran
// the schema and left the file unusable.
TEST(Database, NegativeSchemaVersionIsRefusedAndLeftAsItWas) {
  TempDir dir;
  {
    Database db(dir.db());
    db.execute("PRAGMA journal_mode = DELETE");
    db.execute("PRAGMA user_version = -3");
  }
  const std::string message = refusal(dir.db());
  EXPECT_NE(message.find("schema version -3"), std::string::npos) << message;
  EXPECT_NE(refusal(dir.db(), Database::Mode::kReadOnly).find("-3"), std::string::npos);
  EXPECT_EQ(journal_mode(dir.db()), "delete");
}

TEST(Database, AVersionWithoutRigsTablesIsRefused) {
  TempDir dir;
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(dir.db().c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(
        sqlite3_exec(raw, "CREATE TABLE t (x); PRAGMA user_version = 1", nullptr, nullptr, nullptr),
        SQLITE_OK);
    sqlite3_close(raw);
  }
  EXPECT_NE(refusal(dir.db()).find("not rig's tables"), std::string::npos);
}

}  // namespace
}  // namespace rig::db
