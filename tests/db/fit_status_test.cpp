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
  const int64_t bad =
      store.add_fit(s, {}, a_result(),
                    {FitStatus::kRejected, {"after RMS on the test set is worse than before"}});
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
  EXPECT_EQ(store.accepted_fit(other)->id, elsewhere);            // another session's stays
  EXPECT_THROW(store.accept_fit(s, elsewhere, "dan"), NotFound);  // not this session's fit
}

// A list reads the accepted and the latest fit's heads in one query: each head says what the
// whole record says of the fit's standing, and nothing of its stored result is needed.
TEST(FitStatus, FitHeadsAreTheAcceptedAndTheLatestAsTheirRecordsSayThem) {
  TempDir dir;
  Store store(dir.db());
  const int64_t s = store.create_session({.source = "import", .tool_version = "test"});
  EXPECT_FALSE(store.fit_heads(s).latest);
  EXPECT_FALSE(store.fit_heads(s).accepted);
  const int64_t first = store.add_fit(s, {}, a_result());
  const int64_t rejected = store.add_fit(s, {}, a_result(), {FitStatus::kRejected, {"too few"}});
  SessionFitHeads heads = store.fit_heads(s);
  ASSERT_TRUE(heads.latest);
  EXPECT_FALSE(heads.accepted);
  EXPECT_EQ(heads.latest->id, rejected);
  EXPECT_EQ(heads.latest->status, FitStatus::kRejected);
  EXPECT_EQ(heads.latest->reasons, std::vector<std::string>{"too few"});
  EXPECT_EQ(heads.latest->model, std::string(solver::to_string(a_result().model)));
  EXPECT_EQ(heads.latest->after_rms_nT.value_or(-1), 5.0);

  store.accept_fit(s, first, "ana");
  heads = store.fit_heads(s);
  ASSERT_TRUE(heads.accepted && heads.latest);
  EXPECT_EQ(heads.accepted->id, first);
  EXPECT_EQ(heads.accepted->accepted_by, store.fit(s, first).accepted_by);
  EXPECT_EQ(heads.accepted->accepted_at, store.fit(s, first).accepted_at);
  EXPECT_EQ(heads.latest->id, rejected);

  const int64_t newest = store.add_fit(s, {}, a_result());
  store.accept_fit(s, newest, "ben");
  heads = store.fit_heads(s);
  ASSERT_TRUE(heads.accepted && heads.latest);
  EXPECT_EQ(heads.accepted->id, newest);
  EXPECT_EQ(heads.latest->id, newest);
  EXPECT_EQ(heads.latest->status, FitStatus::kAccepted);
  EXPECT_THROW(store.fit_heads(s + 1), NotFound);
}

}  // namespace
}  // namespace rig::db
