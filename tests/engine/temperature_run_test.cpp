// Issue 31, item 3: a run at temperature points against the simulator's chamber over Modbus.
// A quick chamber (lags of seconds, a steep ramp) so that each point soaks in a few real seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine_fixture.h"
#include "rig/drivers/chamber.h"
#include "rig/procedures/temperature_points.h"

namespace rig::testing {
namespace {

constexpr const char* kProcedure = R"(name = "thermal4"

[[phase]]
name = "reference"

[sampling]
samples = 3
rate_hz = 10.0
settle_s = 0.2

[temperature]
points = [25, 30]
soak = { within_C = 0.3, for_min = 0.5 }
timeout_min = 10

[[attitude]]
label = "a"
phi = 0.0
gamma = 0.0
theta = 0.0

[[attitude]]
label = "b"
phi = 90.0
gamma = 30.0
theta = 0.0

[[attitude]]
label = "c"
phi = 180.0
gamma = 0.0
theta = 45.0

[[attitude]]
label = "d"
phi = 270.0
gamma = -30.0
theta = -45.0

[fit]
model = "attitude"
)";

class TemperatureRun : public EngineOnSimulator {
 protected:
  void SetUp() override { start_chamber(0.0); }

  // The simulator with a quick chamber, hunting by `hunt_c` around its air temperature.
  void start_chamber(double hunt_c, std::string procedure_text = kProcedure) {
    drivers::MagneticTruth truth = drivers::default_truth();
    truth.temperature_c = 20.0;
    truth.chamber_lag_s = 10.0;
    truth.sensor_lag_s = 15.0;
    truth.chamber_hunt_c = hunt_c;
    truth.chamber_hunt_period_s = 60.0;
    const std::string file = (dir_ / "quick-chamber.toml").string();
    std::string profile = drivers::load_default_profile().text;
    const std::string ramp = "ramp_C_per_min = 2.0";
    profile.replace(profile.find(ramp), ramp.size(), "ramp_C_per_min = 30.0");
    std::ofstream(file) << profile;
    SimDevice device;
    device.profile_file = file;
    start_simulator({}, truth, device);
    procedure_ = procedures::parse_procedure(procedure_text, "thermal4.toml");
    plan_ = procedures::plan(procedure_, profile_);
    plan_sampling_ = procedures::sampling_rule(procedure_, profile_);
    session_ = new_session(procedure_);
  }

  procedures::RunOutcome run_points(const procedures::StopRequest& stop,
                                    std::function<void(const procedures::Progress&)> on = {}) {
    auto turntable = drivers::make_turntable(profile_);
    auto magnetometer = drivers::make_magnetometer(profile_);
    auto fixture = drivers::make_fixture(profile_);
    auto chamber = drivers::make_chamber(profile_);
    chamber->connect();
    procedures::RunOptions options;
    options.sampling = plan_sampling_;
    options.time_scale = speed_;
    options.soak = plan_.soak;
    options.soak_timeout = plan_.temperature->timeout;
    options.soak_poll = std::chrono::milliseconds(500);  // simulated: 12.5 ms real
    options.on_progress = std::move(on);
    procedures::UnattendedOperator op;
    procedures::RunEngine engine({.turntable = *turntable,
                                  .magnetometer = *magnetometer,
                                  .fixture = fixture.get(),
                                  .chamber = chamber.get()},
                                 store_, options, op, stop);
    return engine.run(session_, procedures::run_phases(plan_));
  }

  procedures::Procedure procedure_;
  procedures::Plan plan_;
  int64_t session_ = 0;
};

TEST_F(TemperatureRun, EachPointIsSoakedBeforeItsStepsAndEverySampleIsInsideTheBand) {
  procedures::StopRequest stop;
  std::vector<std::string> soaking;
  const auto outcome = run_points(stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kSoaking) soaking.push_back(p.message);
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  const auto steps = store_.steps(session_);
  ASSERT_EQ(steps.size(), 8u);
  EXPECT_EQ(steps[0].label, "a@25C");
  EXPECT_EQ(steps[7].label, "d@30C");
  // The soak rule held before sampling, checked from the stored temperatures: every sample of a
  // point's steps within 0.3 C of it (and the register's 0.01 C, the simulator's 0.02 C noise).
  // The chamber's air too, stored with each step as it was sampled.
  for (const auto& step : steps) {
    const double point = step.label.find("@25C") != std::string::npos ? 25.0 : 30.0;
    ASSERT_TRUE(step.chamber_C) << step.label;
    EXPECT_NEAR(*step.chamber_C, point, 0.3 + 0.1) << step.label;
    for (const auto& s : store_.samples(step.id)) {
      ASSERT_TRUE(s.temperature_C);
      EXPECT_NEAR(*s.temperature_C, point, 0.3 + 0.1) << step.label;
    }
  }
  // The soak said where it was: temperature, rate and what the rule still needs.
  ASSERT_FALSE(soaking.empty());
  EXPECT_NE(soaking.front().find("soaking at 25.0 C: air "), std::string::npos) << soaking.front();
  EXPECT_NE(soaking.front().find("C/min"), std::string::npos) << soaking.front();
  bool holding = false;
  for (const auto& m : soaking)
    holding = holding || m.find("min more to hold") != std::string::npos;
  EXPECT_TRUE(holding);
  int soaked = 0;
  for (const auto& e : store_.events(session_)) soaked += e.kind == "soaked" ? 1 : 0;
  EXPECT_EQ(soaked, 2);
}

TEST_F(TemperatureRun, AChamberThatNeverSettlesStopsAtTheTimeoutWithNothingSampled) {
  std::string text = kProcedure;
  text.replace(text.find("timeout_min = 10"), 16, "timeout_min = 2");
  start_chamber(1.0, text);  // the air swings by 1 C for ever: never within 0.3 C for 30 s
  procedures::StopRequest stop;
  std::vector<std::string> soaking;
  try {
    run_points(stop, [&](const procedures::Progress& p) {
      if (p.state == procedures::RunState::kSoaking) soaking.push_back(p.message);
    });
    ADD_FAILURE() << "the run did not stop";
  } catch (const drivers::DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not soak at 25.0 C within the procedure's timeout of 2.0 min"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("nothing was sampled at this point"), std::string::npos) << what;
  }
  EXPECT_FALSE(soaking.empty());  // it waited, and said so
  EXPECT_TRUE(store_.steps(session_).empty());
  const auto session = store_.session(session_);
  EXPECT_EQ(session.status, db::SessionStatus::kInterrupted);
  EXPECT_NE(session.status_reason.value_or("").find("did not soak"), std::string::npos);
  EXPECT_TRUE(table_stopped());
}

TEST_F(TemperatureRun, CtrlCDuringASoakStopsThereAndResumeReturnsToThatPoint) {
  procedures::StopRequest stop;
  int at_30 = 0;
  // Stopped in the second point's soak, once the first point's steps are stored.
  const auto outcome = run_points(stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kSoaking &&
        p.message.find("at 30.0 C") != std::string::npos && ++at_30 == 3)
      stop.request();
  });
  EXPECT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  EXPECT_NE(outcome.reason.find("while soaking at 30 C"), std::string::npos) << outcome.reason;
  EXPECT_EQ(store_.steps(session_).size(), 4u);
  EXPECT_TRUE(table_stopped());
  procedures::StopRequest again;
  std::vector<std::string> soaking;
  const auto resumed = run_points(again, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kSoaking) soaking.push_back(p.message);
  });
  ASSERT_EQ(resumed.status, db::SessionStatus::kCompleted) << resumed.reason;
  EXPECT_EQ(resumed.steps_already_done, 4);
  EXPECT_EQ(resumed.steps_completed, 4);
  ASSERT_FALSE(soaking.empty());
  for (const auto& m : soaking) EXPECT_NE(m.find("at 30.0 C"), std::string::npos) << m;
}

TEST_F(TemperatureRun, ValidateCountsTheSoaksAndRefusesARigWithoutAChamber) {
  // Each point's steps, and a soak from the room to 25 C, then 25 to 30 C.
  EXPECT_GT(plan_.total.soak_s, 2 * 30.0);
  EXPECT_NEAR(plan_.total.soak_s,
              procedures::soak_estimate_s(*profile_.chamber, 20.0, 25.0, plan_.soak) +
                  procedures::soak_estimate_s(*profile_.chamber, 25.0, 30.0, plan_.soak),
              1e-9);
  drivers::RigProfile no_chamber = profile_;
  no_chamber.chamber.reset();
  try {
    procedures::plan(procedure_, no_chamber);
    ADD_FAILURE() << "planned without a chamber";
  } catch (const procedures::ProcedureError& e) {
    EXPECT_NE(std::string(e.what()).find("thermal4.toml:11: [temperature] needs a thermal chamber"),
              std::string::npos)
        << e.what();
  }
}

TEST(TemperaturePoints, BadEntriesAreRefusedWithTheirLine) {
  std::string text = kProcedure;
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    try {
      procedures::parse_procedure(t, "thermal4.toml");
    } catch (const procedures::ProcedureError& e) {
      return std::string(e.what());
    }
    return std::string("parsed");
  };
  EXPECT_NE(
      refused("points = [25, 30]", "points = []").find("thermal4.toml:12: 'temperature.points'"),
      std::string::npos);
  EXPECT_NE(refused("points = [25, 30]", "points = [25, 25]").find("repeats"), std::string::npos);
  EXPECT_NE(refused("within_C = 0.3", "within_C = 0").find("'temperature.soak.within_C'"),
            std::string::npos);
  EXPECT_NE(refused("timeout_min = 10", "timeout_min = 0").find("'temperature.timeout_min'"),
            std::string::npos);
  EXPECT_NE(refused("timeout_min = 10", "timeout = 10").find("timeout"), std::string::npos);
  EXPECT_EQ(procedures::point_label("a", -20.0), "a@-20C");
  EXPECT_EQ(procedures::point_label("a", 22.5), "a@22.5C");
}

}  // namespace
}  // namespace rig::testing
