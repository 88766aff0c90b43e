// Store's run leases (schema version 3): the SQL side of "two processes never drive one session".
#include <gtest/gtest.h>

#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

RunLease lease_of(int64_t session, int64_t pid, std::string host = "bench-1") {
  return {session, std::move(host), pid, "boot:1", "", ""};
}

int64_t running(Store& store) {
  const int64_t id = store.create_session({.source = "run", .tool_version = "test"});
  store.set_session_status(id, SessionStatus::kRunning);
  return id;
}

TEST(Lease, ASecondProcessIsRefusedWhileTheHolderMayLive) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = running(store);
  store.acquire_lease(lease_of(id, 100), {});
  try {
    store.acquire_lease(lease_of(id, 200), [](const RunLease&) { return false; });
    FAIL() << "two processes hold one session";
  } catch (const LeaseHeld& e) {
    EXPECT_EQ(e.holder().pid, 100);
    EXPECT_NE(std::string(e.what()).find("pid 100 on bench-1"), std::string::npos) << e.what();
  }
  store.acquire_lease(lease_of(id, 100), {});  // the holder itself may take it again
  ASSERT_EQ(store.leases().size(), 1u);
  EXPECT_EQ(store.leases()[0].pid, 100);
}

TEST(Lease, ATakeOverLeavesTheOldHolderWithoutItsLease) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = running(store);
  store.acquire_lease(lease_of(id, 100), {});
  EXPECT_TRUE(store.touch_lease(id, 100));
  store.acquire_lease(lease_of(id, 200), [](const RunLease& holder) { return holder.pid == 100; });
  EXPECT_FALSE(store.touch_lease(id, 100));  // the old run learns it lost the session
  EXPECT_TRUE(store.touch_lease(id, 200));
  store.release_lease(id, 100);  // not its lease any more: nothing happens
  EXPECT_EQ(store.leases().size(), 1u);
  store.release_lease(id, 200);
  EXPECT_TRUE(store.leases().empty());
}

TEST(Lease, AnAbandonedRunIsInterruptedOnlyWhileItsLeaseIsUnchanged) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = running(store);
  store.acquire_lease(lease_of(id, 100), {});
  EXPECT_FALSE(store.interrupt_abandoned(id, 999, "wrong holder"));
  EXPECT_EQ(store.session(id).status, SessionStatus::kRunning);
  EXPECT_TRUE(store.interrupt_abandoned(id, 100, "process 100 on bench-1 is gone"));
  const SessionRecord s = store.session(id);
  EXPECT_EQ(s.status, SessionStatus::kInterrupted);
  EXPECT_EQ(s.status_reason.value_or(""), "process 100 on bench-1 is gone");
  EXPECT_TRUE(store.leases().empty());
  EXPECT_EQ(store.events(id).back().kind, "interrupted");
  EXPECT_FALSE(store.interrupt_abandoned(id, 0, "again"));  // no longer running
}

TEST(Lease, AnUnknownSessionHasNoLease) {
  TempDir dir;
  Store store(dir.db());
  EXPECT_THROW(store.acquire_lease(lease_of(42, 1), {}), NotFound);
}

}  // namespace
}  // namespace rig::db
