// Managed fits (schema version 4): a fit is stored a candidate or rejected with its reasons, and
// one fit per session is accepted, recorded with who and when.
#include <gtest/gtest.h>

#include "fit_fixture.h"
#include "rig/db/store.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using testing::TempDir;

solver::FitResult a_result() {
  solver::FitResult r;
  r.fit_set.after.rms = 5.0;
  return r;
}

TEST(FitStatus, ANewFitIsACandidateOrRejectedWithItsReasons) {
  TempDir dir;
  Store store(dir.db());
  const int64_t s = store.create_session({.source = "import", .tool_version = "test"});
  const int64_t good = store.add_fit(s, {}, a_result());
  const int64_t bad = store.add_fit(
      s, {}, a_result(), {FitStatus::kRejected, {"after RMS on the test set is worse than before"}});
  EXPECT_EQ(store.fit(s, good).status, FitStatus::kCandidate);
  const FitRecord rejected = store.fit(s, bad);
  EXPECT_EQ(rejected.status, FitStatus::kRejected);
  ASSERT_EQ(rejected.reasons.size(), 1u);
  EXPECT_EQ(rejected.reasons[0], "after RMS on the test set is worse than before");
  EXPECT_FALSE(store.accepted_fit(s));
  EXPECT_THROW(store.add_fit(s, {}, a_result(), {FitStatus::kAccepted, {}}), std::invalid_argument);
}

TEST(FitStatus, OneFitPerSessionIsAcceptedWithWhoAndWhen) {
  TempDir dir;
  Store store(dir.db());
  const int64_t s = store.create_session({.source = "import", .tool_version = "test"});
  const int64_t other = store.create_session({.source = "import", .tool_version = "test"});
  const int64_t first = store.add_fit(s, {}, a_result());
  const int64_t second = store.add_fit(s, {}, a_result());
  const int64_t elsewhere = store.add_fit(other, {}, a_result());
  store.accept_fit(s, first, "ana");
  store.accept_fit(other, elsewhere, "ben");
  store.accept_fit(s, second, "carl");
  const auto accepted = store.accepted_fit(s);
  ASSERT_TRUE(accepted);
  EXPECT_EQ(accepted->id, second);
  EXPECT_EQ(accepted->accepted_by.value_or(""), "carl");
  EXPECT_TRUE(accepted->accepted_at);
  EXPECT_EQ(store.fit(s, first).status, FitStatus::kCandidate);
  EXPECT_FALSE(store.fit(s, first).accepted_by);
  EXPECT_EQ(store.accepted_fit(other)->id, elsewhere);  // another session's stays
  EXPECT_THROW(store.accept_fit(s, elsewhere, "dan"), NotFound);  // not this session's fit
}

}  // namespace
}  // namespace rig::db
