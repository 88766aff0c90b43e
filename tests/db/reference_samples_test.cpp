// The reference magnetometer's samples (issue 28; schema v11): stored as read, gaps as gaps,
// deleted with their session, and a version-10 database migrates to hold them.
#include "rig/db/reference_samples.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

TEST(ReferenceSamples, ReadBackInTimeOrderWithTheirGapsAndOnceEach) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  const std::vector<ReferenceSample> written{
      {2'000'000, solver::Vec3(1.5, -2.25, 3.0)},
      {1'000'000, solver::Vec3(-17811.0, 24485.0, 35504.0)},
      {2'500'000, std::nullopt},  // the reference did not answer
  };
  add_reference_samples(store, id, written);
  add_reference_samples(store, id, std::vector<ReferenceSample>{written[0]});  // read twice
  const auto read = reference_samples(store, id);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].time_us, 1'000'000);
  EXPECT_EQ(*read[0].field_nT, *written[1].field_nT);
  EXPECT_EQ(*read[1].field_nT, *written[0].field_nT);
  EXPECT_FALSE(read[2].field_nT);
  const ReferenceSummary summary = reference_summary(store, id);
  EXPECT_EQ(summary.samples, 2);
  EXPECT_EQ(summary.failures, 1);
  EXPECT_EQ(summary.first_us, 1'000'000);
  EXPECT_EQ(summary.last_us, 2'500'000);
  EXPECT_THROW(reference_samples(store, id + 1), NotFound);
  store.delete_session(id);
  const int64_t other = store.create_session({.source = "run", .tool_version = "t"});
  EXPECT_TRUE(reference_samples(store, other).empty());
  Statement left(store.database(), "SELECT count(*) FROM reference_samples");
  left.step();
  EXPECT_EQ(left.get_int(0), 0);
}

TEST(ReferenceSamples, AreKeptOrNotWithTheCallersTransaction) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  {
    Transaction transaction(store.database());
    add_reference_samples(store, id, std::vector<ReferenceSample>{{1, solver::Vec3(1, 2, 3)}});
  }  // rolled back: the step they belonged to was not stored
  EXPECT_TRUE(reference_samples(store, id).empty());
}

// ---- A database made by schema v10 (tests/data/schema-v10, written by rig before issue 28) ----

TEST(SchemaV10Database, MigratesToHoldReferenceSamples) {
  TempDir dir;
  std::filesystem::copy_file(std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v10" / "v10.db",
                             dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_EQ(store.session(1).notes, "schema v10 fixture");
  EXPECT_EQ(store.fit(1).result.readings.size(), 8u);
  EXPECT_TRUE(reference_samples(store, 1).empty());
  add_reference_samples(store, 1, std::vector<ReferenceSample>{{5, solver::Vec3(1, 2, 3)}});
  EXPECT_EQ(reference_samples(store, 1).size(), 1u);
  // A sample of no session is refused.
  EXPECT_THROW(add_reference_samples(store, 99, std::vector<ReferenceSample>{{5, std::nullopt}}),
               Error);
}

}  // namespace
}  // namespace rig::db
