// What the engine tells while it runs: the prompt before anything moves, an ETA that starts
// from the plan on the rig's clock and counts down, the measured attitude and field.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

// Confirms every prompt and notes when it was asked, among the engine's progress.
class RecordingOperator final : public procedures::Operator {
 public:
  explicit RecordingOperator(std::vector<std::string>& log) : log_(log) {}
  bool confirm(const procedures::Phase& phase) override {
    log_.push_back("confirm " + phase.name);
    return true;
  }

 private:
  std::vector<std::string>& log_;
};

TEST_F(EngineOnSimulator, ThePromptComesBeforeHomingAndTheEtaCountsDownFromThePlan) {
  Prepared p = prepare("quick6.toml");
  p.plan.phases[0].phase.prompt = "Take the carrier away from the sensor.";
  const auto phases = procedures::run_phases(p.plan);
  double planned_s = 0;
  for (const auto& phase : phases)
    planned_s += phase.estimated_step_seconds * static_cast<double>(phase.attitudes.size());

  std::vector<std::string> log;
  std::vector<procedures::Progress> stored;
  double first_eta = -1;
  auto turntable = drivers::make_turntable(profile_);
  auto magnetometer = drivers::make_magnetometer(profile_);
  auto fixture = drivers::make_fixture(profile_);
  procedures::RunOptions options;
  options.sampling = p.procedure.sampling;
  options.time_scale = kSpeed;
  options.on_progress = [&](const procedures::Progress& progress) {
    if (first_eta < 0) first_eta = progress.eta_seconds;
    if (progress.message == "homing") log.push_back("homing");
    if (progress.state == procedures::RunState::kStoring) stored.push_back(progress);
  };
  RecordingOperator op(log);
  procedures::StopRequest stop;
  procedures::RunEngine engine({*turntable, *magnetometer, fixture.get()}, store_, options, op,
                               stop);
  const procedures::RunOutcome outcome = engine.run(p.session, phases);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted);

  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0], "confirm reference");
  EXPECT_EQ(log[1], "homing");
  // Real seconds: the plan's rig seconds on the simulator's clock.
  EXPECT_NEAR(first_eta, planned_s / kSpeed, 1e-9);
  ASSERT_EQ(stored.size(), 6u);
  EXPECT_LT(stored.back().eta_seconds, stored.front().eta_seconds);
  for (const auto& s : stored) {
    ASSERT_TRUE(s.measured);
    ASSERT_TRUE(s.field_nT);
    EXPECT_GT(s.field_nT->norm(), 1000.0);
  }
}

}  // namespace
}  // namespace rig::testing
