#include "rig/app/run/run.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vector>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/run/demo.h"
#include "rig/app/run/turntable_actions.h"
#include "rig/drivers/simulator.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

const std::string kQuick6 = std::string(RIG_PROCEDURES_DIR) + "/quick6.toml";
constexpr double kSpeed = 50.0;

// Records what the run told; asks the run to stop once `stop_after` steps are stored.
class Recorder final : public RunObserver {
 public:
  Recorder(procedures::StopRequest* stop, int stop_after) : stop_(stop), stop_after_(stop_after) {}
  void progress(const procedures::Progress& p) override {
    states.push_back(p.state);
    if (p.state == procedures::RunState::kStoring && ++stored == stop_after_ && stop_)
      stop_->request();
  }
  void note(const std::string& message) override { notes.push_back(message); }

  std::vector<procedures::RunState> states;
  std::vector<std::string> notes;
  int stored = 0;

 private:
  procedures::StopRequest* stop_;
  int stop_after_;
};

class AppRun : public ::testing::Test {
 protected:
  void SetUp() override {
    drivers::SimOptions options;
    options.profile = load_rig_profile({});
    options.port = 0;
    options.speed = kSpeed;
    sim_.emplace(options);
    sim_->start();
    profile_ = load_rig_profile({"", sim_->host() + ":" + std::to_string(sim_->port())});
  }
  void TearDown() override { sim_->stop(); }

  TempDir dir_;
  std::optional<drivers::Simulator> sim_;
  drivers::RigProfile profile_;
};

TEST_F(AppRun, AStoppedRunResumesFromItsFirstUnfinishedStepAndEndsWithTheReport) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const RunPlan run = plan_run(kQuick6, profile_);
  const int64_t id = create_run_session(store, run, {});
  procedures::UnattendedOperator op;

  procedures::StopRequest stop;
  Recorder first(&stop, 2);
  const RunResult stopped = execute_run(store, id, run, {true, kSpeed}, op, stop, first);
  EXPECT_EQ(stopped.outcome.status, db::SessionStatus::kInterrupted);
  EXPECT_EQ(stopped.outcome.steps_completed, 2);
  EXPECT_FALSE(stopped.report);
  EXPECT_EQ(store.session(id).status, db::SessionStatus::kInterrupted);

  Recorder second(nullptr, 0);
  const RunPlan again = plan_resume(store, id, profile_, /*force=*/false, second);
  procedures::StopRequest no_stop;
  const RunResult resumed = execute_run(store, id, again, {true, kSpeed}, op, no_stop, second);
  EXPECT_EQ(resumed.outcome.status, db::SessionStatus::kCompleted);
  EXPECT_EQ(resumed.outcome.steps_already_done, 2);
  EXPECT_EQ(resumed.outcome.steps_total, 6);
  EXPECT_EQ(second.stored, 4);
  ASSERT_TRUE(resumed.report);
  EXPECT_EQ(resumed.report->fit.result.model, solver::Model::kAttitude);
  EXPECT_THROW(plan_resume(store, id, profile_, false, second), std::invalid_argument);
}

TEST_F(AppRun, ResumingWithAnotherProfileIsRefusedUnlessForced) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const RunPlan run = plan_run(kQuick6, profile_);
  const int64_t id = create_run_session(store, run, {});
  store.set_session_status(id, db::SessionStatus::kInterrupted, "test");
  drivers::RigProfile other = profile_;
  other.text += "\n# edited\n";
  Recorder recorder(nullptr, 0);
  EXPECT_THROW(plan_resume(store, id, other, false, recorder), std::invalid_argument);
  EXPECT_NO_THROW(plan_resume(store, id, other, true, recorder));
}

TEST_F(AppRun, TheTurntableActionsHomeStopAndResetTheTable) {
  procedures::StopRequest no_stop;
  const auto homed = home_turntable(profile_, std::chrono::seconds(60), no_stop);
  ASSERT_TRUE(homed);
  EXPECT_TRUE(homed->all_homed());
  EXPECT_TRUE(homed->enabled);
  const drivers::TurntableStatus stopped = stop_turntable(profile_);
  EXPECT_FALSE(stopped.any_moving());
  const drivers::TurntableStatus reset = reset_turntable(profile_);
  EXPECT_TRUE(reset.enabled);
  EXPECT_FALSE(reset.fault);
  EXPECT_EQ(turntable_status_json(reset)["axes"].size(), 3u);
}

TEST(AppDemo, RunsToTheReportAndLeavesNothingInTheTemporaryFolder) {
  TempDir tmp;
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  setenv("TMPDIR", tmp.path().c_str(), 1);
  DemoRequest request;
  request.procedure = kQuick6;
  request.speed = kSpeed;
  procedures::StopRequest stop;
  Recorder recorder(nullptr, 0);
  const DemoResult result = run_demo(request, stop, recorder);
  if (old)
    setenv("TMPDIR", saved.c_str(), 1);
  else
    unsetenv("TMPDIR");

  EXPECT_EQ(result.run.outcome.status, db::SessionStatus::kCompleted);
  EXPECT_TRUE(result.run.report);
  EXPECT_FALSE(result.kept);
  EXPECT_EQ(recorder.stored, 6);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

}  // namespace
}  // namespace rig::app::testing
