#include "rig/app/review/sessions.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_test_util.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

db::Step step(const std::string& phase, int index, db::StepStatus status) {
  db::Step s;
  s.phase = phase;
  s.index = index;
  s.label = "a" + std::to_string(index);
  s.commanded = {10.0 * index, 0, 0};
  if (status == db::StepStatus::kCompleted) s.mean_nT = solver::Vec3(30000, 1000, 40000);
  s.status = status;
  return s;
}

TEST(Sessions, AnImportCountsItsStepsReadingsAndPairs) {
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  import_paper(store);
  const auto sessions = list_sessions(store);
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].steps, 16);
  EXPECT_EQ(sessions[0].steps_completed, 16);
  EXPECT_EQ(sessions[0].readings, 16);
  EXPECT_EQ(sessions[0].pairs, 8);
  EXPECT_FALSE(sessions[0].latest_fit);
}

// An interrupted single-phase run: what it has is readings, though no pair.
TEST(Sessions, AnInterruptedSinglePhaseRunCountsTheReadingsItTook) {
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  db::NewSession run;
  run.source = "run";
  const int64_t id = store.create_session(run);
  store.add_step(id, step("carrier", 0, db::StepStatus::kCompleted));
  store.add_step(id, step("carrier", 1, db::StepStatus::kCompleted));
  store.add_step(id, step("carrier", 2, db::StepStatus::kPending));
  store.set_session_status(id, db::SessionStatus::kInterrupted, "stopped");

  const SessionDetail detail = show_session(store, id);
  EXPECT_EQ(detail.summary.steps, 3);
  EXPECT_EQ(detail.summary.steps_completed, 2);
  EXPECT_EQ(detail.summary.readings, 2);
  EXPECT_EQ(detail.summary.pairs, 0);
  const nlohmann::json json = session_detail_json(detail);
  EXPECT_EQ(json["readings"], 2);
  EXPECT_EQ(json["status"], "interrupted");
  EXPECT_EQ(json["steps"].size(), 3u);
}

TEST(Sessions, AnUnknownSessionIsNotFound) {
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  EXPECT_THROW(show_session(store, 7), db::NotFound);
}

}  // namespace
}  // namespace rig::app::testing
