// Batches (schema v11, issue 29): the sessions of one run of several sensors, and the
// migration of a version-10 database.
#include <gtest/gtest.h>

#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

int64_t new_session(Store& store, const std::string& serial) {
  return store.create_session({.source = "run", .sensor = serial, .tool_version = "t"});
}

TEST(StoreBatches, GroupsSessionsInSlotOrderAndFindsTheBatchOfEach) {
  TempDir dir;
  Store store(dir.db());
  const int64_t a = new_session(store, "SN-1");
  const int64_t b = new_session(store, "SN-2");
  const int64_t alone = new_session(store, "SN-3");
  const std::vector<BatchMember> members{{"slot2", b}, {"slot1", a}};
  const int64_t id = store.create_batch(members, "lab-rig");
  const BatchRecord batch = store.batch(id);
  ASSERT_EQ(batch.members.size(), 2u);
  EXPECT_EQ(batch.members[0].slot, "slot2");
  EXPECT_EQ(batch.members[0].session_id, b);
  EXPECT_EQ(batch.host, "lab-rig");
  EXPECT_EQ(store.batch_of(a), id);
  EXPECT_FALSE(store.batch_of(alone));
  EXPECT_THROW(store.batch(id + 1), NotFound);
  // A session is in one batch at most; a slot once per batch; nothing is half written.
  const std::vector<BatchMember> again{{"slot1", alone}, {"slot9", a}};
  EXPECT_THROW(store.create_batch(again, std::nullopt), Error);
  EXPECT_FALSE(store.batch_of(alone));
  // Deleting a member's session takes it out of its batch.
  store.delete_session(b);
  EXPECT_EQ(store.batch(id).members.size(), 1u);
}

// A version-10 file (this build's schema before migrations 11 to 15: its batch tables, its
// reference samples, its set-aside blocks, its fits' summaries and its steps' chamber
// temperatures dropped)
// migrates on open, with its sessions as they were.
TEST(StoreBatches, AVersion10DatabaseMigrates) {
  TempDir dir;
  int64_t id = 0;
  {
    Store store(dir.db());
    id = new_session(store, "SN-OLD");
    store.database().execute(
        "DROP TABLE batch_sensors; DROP TABLE batches; DROP TABLE reference_samples; "
        "DROP TABLE set_aside_samples; DROP TABLE set_aside_blocks; DROP TABLE fit_summaries; "
        "DROP TABLE step_chamber; PRAGMA user_version = 10");
  }
  Store store(dir.db());
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_EQ(store.session(id).sensor, "SN-OLD");
  const std::vector<BatchMember> members{{"slot1", id}};
  EXPECT_EQ(store.batch(store.create_batch(members, std::nullopt)).members.at(0).session_id, id);
}

}  // namespace
}  // namespace rig::db
