// What the engine tells while it runs: the prompt before anything moves, an ETA that starts
// from the plan on the rig's clock and counts down, the measured attitude and field.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <utility>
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
  const double planned_s = p.plan.total.total_s();  // what `rig validate` prints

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
    if (progress.state == procedures::RunState::kHoming && !progress.measured)
      log.push_back("homing");  // once: its later reports say where the axes are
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

// Issue 26, finding 3: the ETA at each step's start, from the second step on, is within 15 %
// of the time the run really has left (before: -61 % at step 2 of the paper's procedure, the
// plan's mean step standing in for each step's own estimate). At a tenth of the rig's time,
// so that the Modbus round trips weigh about as much against a step as they would on a rig.
class EtaOnSimulator : public EngineOnSimulator, public ::testing::WithParamInterface<const char*> {
 protected:
  static constexpr double kEtaSpeed = 10;
  void SetUp() override {
    SimDevice device;
    device.speed = kEtaSpeed;
    start_simulator({}, drivers::default_truth(), device);
  }
};

TEST_P(EtaOnSimulator, IsWithin15PercentOfTheTimeLeftFromTheSecondStepOn) {
  Prepared p = prepare(GetParam());
  using Clock = std::chrono::steady_clock;
  std::vector<std::pair<Clock::time_point, double>> at_step;  // each step's start and ETA
  int step = 0;
  procedures::StopRequest stop;
  ASSERT_EQ(run(p.session, p.plan, stop,
                [&](const procedures::Progress& progress) {
                  if (progress.state != procedures::RunState::kMoving || progress.step == step)
                    return;
                  step = progress.step;
                  at_step.emplace_back(Clock::now(), progress.eta_seconds);
                })
                .status,
            db::SessionStatus::kCompleted);
  const auto end = Clock::now();
  ASSERT_GE(at_step.size(), 6u);
  for (std::size_t k = 1; k < at_step.size(); ++k) {
    const double left = std::chrono::duration<double>(end - at_step[k].first).count();
    EXPECT_NEAR(at_step[k].second, left, 0.15 * left)
        << GetParam() << " step " << k + 1 << " of " << at_step.size();
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, EtaOnSimulator, ::testing::Values("paper.toml", "quick6.toml"),
                         [](const auto& param) {
                           const std::string file = param.param;
                           return file.substr(0, file.find('.'));
                         });

}  // namespace
}  // namespace rig::testing
