// Samples set aside at a step (schema v13): a retried block or one cut short is stored with
// its reason and its samples as read, never in a step's reading, and deleted with its session.
#include "rig/db/set_aside_blocks.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

int64_t rows(Store& store, const char* sql) {
  Statement query(store.database(), sql);
  query.step();
  return query.get_int(0);
}

TEST(SetAsideBlocks, ReadBackAsWrittenInTheOrderTheyWereSetAside) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  const std::vector<Sample> retried{{0.1, solver::Vec3(1.5, -2.25, 3.0), 21.5},
                                    {0.2, solver::Vec3(-17811.0, 24485.0, 35504.0), std::nullopt}};
  add_set_aside_block(store, id, {"b", "a07", 1, "std z 3.20 nT > 2.00 nT", "2026-12-20T05:00:00Z"},
                      retried);
  add_set_aside_block(store, id, {"b", "a08", 1, "cut short: stop now", "2026-12-20T05:00:09Z"},
                      {});  // stopped before its first sample: the attempt is still said
  const auto blocks = set_aside_blocks(store, id);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].block.label, "a07");
  EXPECT_EQ(blocks[0].block.reason, "std z 3.20 nT > 2.00 nT");
  EXPECT_EQ(blocks[0].block.taken, "2026-12-20T05:00:00Z");
  EXPECT_EQ(blocks[0].samples, 2);
  EXPECT_EQ(blocks[1].block.phase, "b");
  EXPECT_EQ(blocks[1].samples, 0);
  const auto samples = set_aside_samples(store, blocks[0].id);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].field_nT, retried[1].field_nT);
  EXPECT_EQ(samples[0].temperature_C, 21.5);
  EXPECT_FALSE(samples[1].temperature_C);
  // No step, and so no reading a fit could use.
  EXPECT_EQ(store.steps(id).size(), 0u);
  EXPECT_THROW(set_aside_blocks(store, id + 1), NotFound);
  EXPECT_THROW(add_set_aside_block(store, id + 1, {"b", "a", 1, "x", "t"}, {}), NotFound);
  store.delete_session(id);
  EXPECT_EQ(rows(store, "SELECT count(*) FROM set_aside_blocks"), 0);
  EXPECT_EQ(rows(store, "SELECT count(*) FROM set_aside_samples"), 0);
}

TEST(SetAsideBlocks, AnEmptyReasonIsRefused) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  EXPECT_THROW(add_set_aside_block(store, id, {"b", "a", 1, "", "t"}, {}), Error);
  EXPECT_TRUE(set_aside_blocks(store, id).empty());
}

TEST(SchemaV10Database, MigratesToHoldSetAsideBlocks) {
  TempDir dir;
  std::filesystem::copy_file(std::filesystem::path(RIG_TEST_DATA_DIR) / "schema-v10" / "v10.db",
                             dir.db());
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_TRUE(set_aside_blocks(store, 1).empty());
  add_set_aside_block(store, 1, {"b", "a01", 2, "not at rest: phi still moving", "t"},
                      std::vector<Sample>{{0.5, solver::Vec3(1, 2, 3), std::nullopt}});
  EXPECT_EQ(set_aside_blocks(store, 1).at(0).samples, 1);
}

}  // namespace
}  // namespace rig::db
