// Real tables from their profile alone, each test run for every shipped vendor-style profile: the
// simulator serves it over loopback, refreshes its status on its own cycle and reports the
// heading in [0, 360); the engine and `rig` drive it.
// - command-word.toml (issue 9): one table-wide status word, command codes, int32
//   millidegrees, no rate registers, a float32 microtesla magnetometer;
// - plc-coils.toml (issue 32): a PLC's level enable coil and pulse coils it clears on its scan,
//   one discrete input per flag, DCBA targets, a uint32 counter and float64 fields.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "engine_fixture.h"
#include "rig/db/set_aside_blocks.h"
#include "rig/solver/fit.h"

namespace rig::testing {
namespace {

const std::string kRig = RIG_BINARY;

struct ShippedProfile {
  const char* name;  // the test's suffix
  const char* file;  // in drivers/profiles
  // What an axis stuck "moving" (gamma) looks like after the stop: a table-wide moving bit
  // cannot say which axis moves, per-axis inputs can.
  const char* stuck_moving;
};

const ShippedProfile kShippedProfiles[] = {
    {"CommandWord", "command-word.toml", "gamma, theta still moving"},
    {"PlcCoils", "plc-coils.toml", "gamma still moving"}};

class ShippedTable : public EngineOnSimulator,
                     public ::testing::WithParamInterface<ShippedProfile> {
 protected:
  void SetUp() override { start({}); }

  std::string file() const { return std::string(RIG_PROFILES_DIR) + "/" + GetParam().file; }

  void start(std::vector<drivers::FaultSpec> faults,
             std::chrono::milliseconds refresh = std::chrono::milliseconds(5)) {
    start_simulator(std::move(faults), drivers::default_truth(),
                    {file(), refresh, /*wrap_continuous=*/true});
  }

  // Every stored step was sampled at rest where commanded: its measured attitude is on the
  // command (in the written turn) and its mean field is the simulator's truth there, which a
  // block taken while turning misses by thousands of nT.
  void expect_taken_at_rest(int64_t session) {
    for (const auto& step : store_.steps(session)) {
      ASSERT_TRUE(step.measured && step.mean_nT) << step.label;
      const auto& c = step.commanded;
      const auto& m = *step.measured;
      EXPECT_NEAR(m.phi_deg, c.phi_deg, 0.02) << step.phase << " " << step.label;
      EXPECT_NEAR(m.gamma_deg, c.gamma_deg, 0.02) << step.phase << " " << step.label;
      EXPECT_NEAR(m.theta_deg, c.theta_deg, 0.02) << step.phase << " " << step.label;
      const bool carrier = step.phase == db::kCarrierPhase;
      const Eigen::Vector3d truth =
          sim_->expected_field({c.phi_deg, c.gamma_deg, c.theta_deg}, carrier);
      EXPECT_LT((*step.mean_nT - truth).cwiseAbs().maxCoeff(), 30.0)
          << step.phase << " " << step.label;
    }
  }
};

TEST_P(ShippedTable, PairedRunReachesTheNoiseFloor) {
  const auto [proc, plan, session] = prepare("paper.toml");
  procedures::StopRequest stop;
  const auto outcome = run(session, plan, stop);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  const auto steps = store_.steps(session);
  ASSERT_EQ(steps.size(), 26u);
  for (const auto& step : steps) {
    // One convention: the written turn, although the device reports [0, 360) and the table was
    // sent the long way round.
    EXPECT_LT(std::abs(step.measured->phi_deg - step.commanded.phi_deg), 0.05) << step.label;
    EXPECT_FALSE(step.unstable) << step.label;
  }
  expect_taken_at_rest(session);
  const auto result = solver::fit(store_.reading_pairs(session), proc.fit);
  EXPECT_GT(result.fit_set.before.max_abs, 300.0);
  EXPECT_LT(result.fit_set.after.rms, 5.0);
  ASSERT_TRUE(result.test_set);
  EXPECT_LT(result.test_set->after.rms, 10.0);
  EXPECT_TRUE(table_stopped());
}

TEST_P(ShippedTable, StatusRefreshOf5To20MsGivesNoSpuriousFailuresOver200Cycles) {
  int cycles = 0;
  for (const int refresh_ms : {5, 10, 15, 20}) {
    start({}, std::chrono::milliseconds(refresh_ms));
    for (int i = 0; i < 50; ++i, ++cycles) {
      // A fresh start each time, as a new `rig` process makes one.
      drivers::ModbusTurntable table(profile_);
      // Short moves: the cycle is about the status, not the travel.
      const drivers::Attitude target{0.25 + 0.25 * (i % 8), 0.5, -0.5};
      try {
        table.connect();
        table.enable();
        table.home();
        drivers::wait_homed(table, std::chrono::seconds(30));
        table.move_to(target);
        const auto s = drivers::wait_in_position(table, target, std::chrono::seconds(30));
        EXPECT_NEAR(s.axes[1].position_deg, 0.5, 0.01);
        table.disable();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "refresh " << refresh_ms << " ms, cycle " << i << ": " << e.what();
      }
    }
  }
  EXPECT_EQ(cycles, 200);
}

TEST_P(ShippedTable, ResumeWhoseFirstMoveIsLongerThanAnyDwellStoresNoReadingTakenInMotion) {
  const auto [proc, plan, session] = prepare("paper.toml");
  procedures::StopRequest stop;
  int stored = 0;
  const auto first = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 2) stop.request();
  });
  ASSERT_EQ(first.status, db::SessionStatus::kInterrupted);
  {
    // Leave the table far from every attitude: the resumed run's first move takes longer than
    // the dwell (0.5 s) many times over.
    drivers::ModbusTurntable table(profile_);
    table.connect();
    table.move_to({200.0, -85.0, 85.0});
    drivers::wait_in_position(table, {200.0, -85.0, 85.0}, std::chrono::seconds(30));
  }
  procedures::StopRequest no_stop;
  const auto resumed = run(session, plan, no_stop);
  ASSERT_EQ(resumed.status, db::SessionStatus::kCompleted) << resumed.reason;
  EXPECT_EQ(store_.steps(session).size(), 26u);
  expect_taken_at_rest(session);
}

TEST_P(ShippedTable, StuckMovingFailsLoudlyAndStoresNothingForTheStep) {
  start({drivers::parse_fault("stuck=gamma")});  // the first move's gamma never reports done
  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  // An axis that still reads "moving" after the stop cannot be confirmed at rest: that is
  // said loudly (exit 3), with the cause first.
  try {
    run(session, plan, stop);
    FAIL() << "the run did not fail";
  } catch (const procedures::StopUnconfirmed& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().stuck_moving), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MAY STILL BE MOVING"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store_.session(session).status, db::SessionStatus::kInterrupted);
  EXPECT_TRUE(store_.steps(session).empty());
}

TEST_P(ShippedTable, StoppingTwoDegreesShortFailsClearlyAndStoresNothingForTheStep) {
  start({drivers::parse_fault("short=theta")});  // the first move's theta stops 2 deg short
  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  try {
    run(session, plan, stop);
    FAIL() << "the run did not fail";
  } catch (const procedures::DeviceStop& e) {
    FAIL() << "a move short of its target is no fault of the table: " << e.what();
  } catch (const drivers::DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stopped off target: theta at"), std::string::npos) << what;
    // "theta at A deg, E deg from T": E is the 2 degrees, give or take the encoder noise.
    const auto comma = what.find("deg, ", what.find("theta at"));
    ASSERT_NE(comma, std::string::npos) << what;
    EXPECT_NEAR(std::abs(std::stod(what.substr(comma + 5))), 2.0, 0.02) << what;
  }
  EXPECT_EQ(store_.session(session).status, db::SessionStatus::kInterrupted);
  EXPECT_TRUE(store_.steps(session).empty());
}

TEST_P(ShippedTable, NoiseBurstGivesAnUnstableStepLeftOutOfTheFit) {
  const auto [proc, plan, session] = prepare("paper.toml");
  procedures::StopRequest stop;
  std::vector<std::string> warnings;
  constexpr int kNoisyStep = 16;  // a carrier step: its pair leaves the fit
  const auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (p.step != kNoisyStep) return;
    if (p.state == procedures::RunState::kSettling)
      sim_->inject(drivers::parse_fault("noise=3000"));
    if (p.state == procedures::RunState::kStoring && !p.warning)
      sim_->inject(drivers::parse_fault("noise=1.5"));
    if (p.warning) warnings.push_back(p.message);
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  int unstable = 0;
  for (const auto& step : store_.steps(session)) {
    if (!step.unstable) continue;
    ++unstable;
    EXPECT_EQ(step.phase, db::kCarrierPhase);
    ASSERT_TRUE(step.stddev_nT);
    EXPECT_GT(step.stddev_nT->maxCoeff(), *proc.sampling.max_stddev_nT);  // its figures
  }
  EXPECT_EQ(unstable, 1);
  ASSERT_EQ(warnings.size(), 1u);  // said at once, through the progress observer
  EXPECT_NE(warnings[0].find("UNSTABLE"), std::string::npos) << warnings[0];
  EXPECT_EQ(store_.reading_pairs(session).size(), 12u);
  EXPECT_EQ(store_.reading_pairs(session, /*include_unstable=*/true).size(), 13u);
  const auto result = solver::fit(store_.reading_pairs(session), proc.fit);
  EXPECT_LT(result.fit_set.after.rms, 5.0);
  // The blocks taken again are kept beside the step, each with why it was taken again.
  const auto retried = db::set_aside_blocks(store_, session);
  ASSERT_EQ(static_cast<int>(retried.size()), plan_sampling_.retries);
  for (std::size_t i = 0; i < retried.size(); ++i) {
    EXPECT_EQ(retried[i].block.phase, db::kCarrierPhase);
    EXPECT_EQ(retried[i].block.attempt, static_cast<int>(i) + 1);
    EXPECT_EQ(retried[i].block.reason.rfind("std ", 0), 0u) << retried[i].block.reason;
    EXPECT_EQ(retried[i].samples, plan_sampling_.samples_per_attitude);
  }
}

TEST_P(ShippedTable, ATableBumpedDuringSamplingIsSentBackAndTheBlockRetaken) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  constexpr int kBumpedStep = 3;
  bool bumped = false;
  // Someone else's client turns the table away while the engine samples (alive to the end: its
  // destructor's stop would end the bump at once).
  drivers::ModbusTurntable other(profile_);
  other.connect();
  const auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (bumped || p.step != kBumpedStep || p.state != procedures::RunState::kSampling) return;
    bumped = true;
    const auto& a = p.attitude->attitude;
    other.move_to({a.phi_deg + 30.0, a.gamma_deg, a.theta_deg});
  });
  ASSERT_TRUE(bumped);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  for (const auto& step : store_.steps(session)) EXPECT_FALSE(step.unstable) << step.label;
  expect_taken_at_rest(session);
  int noted = 0;
  for (const auto& event : store_.events(session)) {
    if (event.kind != "unstable") continue;
    ++noted;
    EXPECT_TRUE(event.message.find("not at rest") != std::string::npos ||
                event.message.find("off attitude") != std::string::npos)
        << event.message;
  }
  EXPECT_EQ(noted, 1);
}

TEST_P(ShippedTable, TheProfilesStdLimitHoldsWhereTheProcedureSetsNone) {
  const procedures::Procedure quick = procedure("quick6.toml");  // no max_stddev_nT
  ASSERT_FALSE(quick.sampling.max_stddev_nT);
  EXPECT_EQ(procedures::sampling_rule(quick, profile_).max_stddev_nT, 50.0);
  const procedures::Procedure paper = procedure("paper.toml");  // its own 20 nT wins
  EXPECT_EQ(procedures::sampling_rule(paper, profile_).max_stddev_nT, 20.0);
}

TEST_P(ShippedTable, AConnectionThatCannotBeMadeExits1NamingHostPortAndLeavesNoSession) {
  const int port = sim_->port();
  sim_.reset();  // nothing listens there any more
  TempDir dir;
  const ProcessResult r = run_process({kRig, "--db", (dir / "rig.db").string(), "--rig", file(),
                                       "--endpoint", "127.0.0.1:" + std::to_string(port), "run",
                                       std::string(RIG_PROCEDURES_DIR) + "/quick6.toml", "--yes"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot connect to 127.0.0.1:" + std::to_string(port)), std::string::npos)
      << r.err;
  if (std::filesystem::exists(dir / "rig.db")) {
    const db::Store reader(dir / "rig.db", db::Database::Mode::kReadOnly);
    EXPECT_TRUE(reader.sessions().empty());
  }
}

TEST_P(ShippedTable, RigMoveReportsWhereTheTableIsAndExits1OffTarget) {
  const std::string endpoint = "127.0.0.1:" + std::to_string(sim_->port());
  const ProcessResult ok =
      run_process({kRig, "--rig", file(), "--endpoint", endpoint, "move", "325.78", "5", "-5"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto at = ok.out.find("in position: phi ");
  ASSERT_NE(at, std::string::npos) << ok.out;
  EXPECT_NEAR(std::stod(ok.out.substr(at + 17)), 325.78, 0.01) << ok.out;

  start({drivers::parse_fault("short=phi")});
  const ProcessResult off =
      run_process({kRig, "--rig", file(), "--endpoint", "127.0.0.1:" + std::to_string(sim_->port()),
                   "move", "40", "0", "0"});
  EXPECT_EQ(off.status, 1) << off.err;
  EXPECT_NE(off.err.find("stopped off target: phi at"), std::string::npos) << off.err;
  EXPECT_NE(off.err.find("deg from 40.000"), std::string::npos) << off.err;
}

// `rig run` as a lab runs it, against a table that fails: stuck and e-stop exit 3 (the table's
// fault, or a stop it cannot confirm), short exits 1 (a device error), as DESIGN.md documents;
// the step in progress stores no reading, every stored step is whole.
class ShippedTableRun : public ShippedTable {
 protected:
  std::vector<std::string> rig_run(const std::filesystem::path& db) const {
    return {kRig,
            "--db",
            db.string(),
            "--rig",
            file(),
            "--endpoint",
            "127.0.0.1:" + std::to_string(sim_->port()),
            "run",
            std::string(RIG_PROCEDURES_DIR) + "/quick6.toml",
            "--yes",
            "--time-scale",
            std::to_string(kSpeed)};
  }
  // The stored steps of session 1: each whole (completed, with its mean).
  static size_t whole_steps(const std::filesystem::path& db) {
    try {
      const db::Store reader(db, db::Database::Mode::kReadOnly);
      size_t n = 0;
      for (const auto& step : reader.steps(1)) {
        EXPECT_EQ(step.status, db::StepStatus::kCompleted) << step.label;
        EXPECT_TRUE(step.mean_nT) << step.label;
        ++n;
      }
      return n;
    } catch (const std::exception&) {
      return 0;  // not created yet
    }
  }
  TempDir dir_;
};

TEST_P(ShippedTableRun, StuckShortAndEstopExitWithTheDocumentedCodeAndStoreNoReadingForTheStep) {
  struct Case {
    const char* fault;  // at the first move
    int exit_code;
    const char* says;
  };
  for (const Case& c : {Case{"stuck=gamma", 3, "MAY STILL BE MOVING"},
                        Case{"short=theta", 1, "stopped off target: theta at"}}) {
    start({drivers::parse_fault(c.fault)});
    const auto db = dir_ / (std::string(c.fault) + ".db");
    const ProcessResult r = run_process(rig_run(db));
    EXPECT_EQ(r.status, c.exit_code) << c.fault << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.fault << ": " << r.err;
    EXPECT_EQ(whole_steps(db), 0u) << c.fault;
  }
  // The e-stop while the run is past its first step.
  start({});
  const auto db = dir_ / "estop.db";
  ChildProcess run(rig_run(db), dir_.path());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (whole_steps(db) < 1 && run.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(run.running()) << read_text(dir_ / "child.stderr");
  sim_->inject(drivers::parse_fault("estop"));
  EXPECT_EQ(run.wait(), 3) << read_text(dir_ / "child.stderr");
  EXPECT_NE(read_text(dir_ / "child.stderr").find("emergency stop"), std::string::npos)
      << read_text(dir_ / "child.stderr");
  const size_t stored = whole_steps(db);
  EXPECT_GE(stored, 1u);
  EXPECT_LT(stored, 12u);  // quick6: 6 attitudes in each of two phases
  const db::Store reader(db, db::Database::Mode::kReadOnly);
  EXPECT_EQ(reader.session(1).status, db::SessionStatus::kInterrupted);
}

INSTANTIATE_TEST_SUITE_P(EveryVendorProfile, ShippedTableRun, ::testing::ValuesIn(kShippedProfiles),
                         [](const auto& test) { return std::string(test.param.name); });

INSTANTIATE_TEST_SUITE_P(EveryVendorProfile, ShippedTable, ::testing::ValuesIn(kShippedProfiles),
                         [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace rig::testing
