// The store's SQL, written once in SQLite's spelling, as the central store's connection sends
// it to PostgreSQL (db/src/pg_connection.h), and the URL as messages show it.
#include <gtest/gtest.h>

#include "pg_connection.h"
#include "rig/db/database.h"

namespace rig::db {
namespace {

TEST(PostgresSql, NumbersSqliteParametersAsSqliteDoes) {
  EXPECT_EQ(postgres_sql("SELECT 1 FROM t WHERE a = ? AND b = ?"),
            "SELECT 1 FROM t WHERE a = $1 AND b = $2");
  // ?N keeps its number, and a bare ? after it is one more than the largest so far.
  EXPECT_EQ(postgres_sql("VALUES (?1, ?1, ?2, ?)"), "VALUES ($1, $1, $2, $3)");
  EXPECT_EQ(postgres_sql("WHERE x = ?12 OR y = ?"), "WHERE x = $12 OR y = $13");
}

TEST(PostgresSql, LeavesQuestionMarksInTextAndNamesAlone) {
  EXPECT_EQ(postgres_sql("SELECT '?', \"a?b\", 'it''s ?' WHERE c = ?"),
            "SELECT '?', \"a?b\", 'it''s ?' WHERE c = $1");
}

TEST(PostgresSql, SqlitesBeginsBecomePostgresqlsAndItsOwnStayAsTheyAre) {
  EXPECT_EQ(postgres_sql("BEGIN IMMEDIATE"), "BEGIN");
  EXPECT_EQ(postgres_sql("BEGIN DEFERRED"), "BEGIN");
  EXPECT_EQ(postgres_sql("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"),
            "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY");
}

TEST(CentralLocation, IsAPostgresqlUrlAndItsPasswordIsNeverShown) {
  EXPECT_TRUE(is_central_location("postgresql://lab@db.example/rig"));
  EXPECT_TRUE(is_central_location("postgres://db/rig"));
  EXPECT_FALSE(is_central_location("rig.db"));
  EXPECT_FALSE(is_central_location("/data/postgresql://x"));
  EXPECT_EQ(redacted_location("postgresql://lab:s3cret@db.example:5432/rig"),
            "postgresql://lab:***@db.example:5432/rig");
  EXPECT_EQ(redacted_location("postgresql://lab@db.example/rig"),
            "postgresql://lab@db.example/rig");
  EXPECT_EQ(redacted_location("postgresql://db.example/rig?host=/tmp"),
            "postgresql://db.example/rig?host=/tmp");
}

}  // namespace
}  // namespace rig::db
