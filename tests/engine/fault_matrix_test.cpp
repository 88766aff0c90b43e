// The fault matrix (issue 10): every way a run or a jog can end early, against the simulator
// over Modbus TCP on 127.0.0.1, with the real `rig` as a process. Each case checks what the
// table was last told (the simulator's command record), that it stands still, the session's
// status and reason, and that the stored steps are whole and unique.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <set>
#include <string>
#include <thread>
#include <tuple>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

using namespace std::chrono_literals;
const std::string kRig = RIG_BINARY;

// Polls `done` every 10 ms for at most `limit`; true when it came true.
template <typename Done>
bool wait_for(Done done, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

class FaultMatrix : public EngineOnSimulator {
 protected:
  // A slower simulator than the engine tests' so that a move or homing lasts long enough to be
  // caught in the middle (real seconds); the run keeps to its clock with --time-scale.
  static constexpr double kSlow = 4.0;

  void start_slow(std::vector<drivers::FaultSpec> faults = {}) {
    sim_.reset();
    drivers::SimOptions options;
    options.profile = profile_file_.empty() ? drivers::load_default_profile()
                                            : drivers::load_profile(profile_file_);
    options.port = 0;
    options.speed = kSlow;
    options.seed = 11;
    options.faults = std::move(faults);
    sim_ = std::make_unique<drivers::Simulator>(options);
    sim_->start();
    profile_ = options.profile;
    drivers::apply_endpoint(profile_, "127.0.0.1:" + std::to_string(sim_->port()));
  }

  std::vector<std::string> rig(std::vector<std::string> args) const {
    std::vector<std::string> argv{kRig, "--db", db_file_.string(), "--endpoint",
                                  "127.0.0.1:" + std::to_string(sim_->port())};
    if (!profile_file_.empty()) argv.insert(argv.end(), {"--rig", profile_file_});
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::vector<std::string> run_args(const std::string& procedure) const {
    return rig({"run", std::string(RIG_PROCEDURES_DIR) + "/" + procedure, "--yes", "--time-scale",
                std::to_string(kSlow)});
  }

  size_t completed_steps() const {
    try {
      const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
      size_t n = 0;
      for (const auto& s : reader.steps(1)) n += s.status == db::StepStatus::kCompleted;
      return n;
    } catch (const std::exception&) {
      return 0;  // not created yet
    }
  }

  std::string last_command() const {
    const auto c = sim_->last_command();
    return c ? c->name : "none";
  }

  // The table stands still (the simulator's truth, not what rig believes).
  void expect_table_at_rest() const {
    EXPECT_TRUE(wait_for([&] { return !sim_->any_axis_moving(); }, 3000ms))
        << "the table is still moving; last command " << last_command();
  }

  // The session is interrupted with a reason containing `why`, its steps whole and unique.
  void expect_session_interrupted(const std::string& why) const {
    const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
    const db::SessionRecord s = reader.session(1);
    EXPECT_EQ(s.status, db::SessionStatus::kInterrupted);
    EXPECT_NE(s.status_reason.value_or("").find(why), std::string::npos)
        << s.status_reason.value_or("(no reason)");
    std::set<std::pair<std::string, std::string>> unique;
    for (const auto& step : reader.steps(1)) {
      EXPECT_EQ(step.status, db::StepStatus::kCompleted) << step.label;
      EXPECT_TRUE(step.mean_nT) << step.label;
      unique.emplace(step.phase, step.label);
    }
    EXPECT_EQ(unique.size(), reader.steps(1).size());
  }

  // Puts the table far from home, so that the run's homing lasts a few real seconds.
  void park_far_from_home() {
    drivers::ModbusTurntable table(profile_);
    table.connect();
    table.enable();
    table.home();
    drivers::wait_homed(table, 60s);
    table.move_to({180.0, 60.0, 60.0});
    drivers::wait_in_position(table, {180.0, 60.0, 60.0}, 60s);
  }

  TempDir run_dir_;
  std::filesystem::path db_file_ = run_dir_ / "run.db";
  std::string profile_file_;  // empty: the shipped default profile
};

// The profiles the signal cases run against: the default, and a PLC's coils (issue 32), whose
// stop is a pulse coil and whose watchdog is its own.
const char* const kMatrixProfiles[] = {"", "plc-coils.toml"};

std::string profile_path(const char* file) {
  return *file ? std::string(RIG_PROFILES_DIR) + "/" + file : std::string();
}
std::string profile_suffix(const char* file) { return *file ? "PlcCoils" : "Default"; }

struct SignalCase {
  int signal;
  const char* reason;  // part of the stored reason
};

class SignalDuringRun : public FaultMatrix,
                        public ::testing::WithParamInterface<std::tuple<SignalCase, const char*>> {
};

// Each terminating signal mid-run: the table is told to stop, the session is interrupted with
// the signal's reason, and the process exits 128 + the signal.
TEST_P(SignalDuringRun, StopsTheTableAndInterruptsTheSession) {
  profile_file_ = profile_path(std::get<1>(GetParam()));
  start_slow();
  const SignalCase c = std::get<0>(GetParam());
  ChildProcess run(run_args("paper.toml"), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return completed_steps() >= 2 || !run.running(); }, 60s));
  ASSERT_TRUE(run.running()) << read_text(run_dir_ / "child.stderr");
  ASSERT_TRUE(wait_for([&] { return sim_->any_axis_moving(); }, 20s));  // caught mid-move
  run.kill(c.signal);
  EXPECT_EQ(run.wait(), 128 + c.signal) << read_text(run_dir_ / "child.stderr");
  EXPECT_EQ(last_command(), "stop");
  expect_table_at_rest();
  expect_session_interrupted(c.reason);
}

INSTANTIATE_TEST_SUITE_P(EverySignal, SignalDuringRun,
                         ::testing::Combine(::testing::Values(SignalCase{SIGINT, "Ctrl-C"},
                                                              SignalCase{SIGTERM, "SIGTERM"},
                                                              SignalCase{SIGHUP, "SIGHUP"},
                                                              SignalCase{SIGQUIT, "SIGQUIT"}),
                                            ::testing::ValuesIn(kMatrixProfiles)),
                         [](const auto& p) {
                           const std::string profile = profile_suffix(std::get<1>(p.param));
                           switch (std::get<0>(p.param).signal) {
                             case SIGINT:
                               return "Int" + profile;
                             case SIGTERM:
                               return "Term" + profile;
                             case SIGHUP:
                               return "Hup" + profile;
                             default:
                               return "Quit" + profile;
                           }
                         });

// The second Ctrl-C during homing acts at once, not when homing is over.
TEST_F(FaultMatrix, SecondCtrlCDuringHomingStopsTheTableWithinAPollPeriod) {
  start_slow();
  park_far_from_home();
  ChildProcess run(run_args("paper.toml"), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return last_command() == "home" && sim_->any_axis_moving(); }, 20s))
      << read_text(run_dir_ / "child.stderr");
  run.kill(SIGINT);
  std::this_thread::sleep_for(50ms);
  run.kill(SIGINT);
  const auto signalled = std::chrono::steady_clock::now();
  EXPECT_EQ(run.wait(), 130) << read_text(run_dir_ / "child.stderr");
  EXPECT_LT(std::chrono::steady_clock::now() - signalled, 1500ms);
  EXPECT_EQ(last_command(), "stop");
  expect_table_at_rest();
  EXPECT_TRUE(sim_->any_axis_moving() == false);
  expect_session_interrupted("Ctrl-C");
  EXPECT_EQ(completed_steps(), 0u);
}

// A dropped SSH session during `rig move`: the jog stops and says so.
TEST_F(FaultMatrix, HangupDuringAMoveStopsTheTable) {
  start_slow();
  ChildProcess move(rig({"move", "170", "50", "40"}), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return last_command() == "move" && sim_->any_axis_moving(); }, 30s))
      << read_text(run_dir_ / "child.stderr");
  move.kill(SIGHUP);
  EXPECT_EQ(move.wait(), 129);
  EXPECT_EQ(last_command(), "stop");
  expect_table_at_rest();
  EXPECT_NE(read_text(run_dir_ / "child.stderr").find("the turntable was stopped"),
            std::string::npos);
}

class SigkillDuringRun : public FaultMatrix, public ::testing::WithParamInterface<const char*> {};

// SIGKILL leaves nothing in rig to stop the table: the controller's watchdog does, and the
// next command marks the session interrupted.
TEST_P(SigkillDuringRun, MidMoveIsStoppedByTheWatchdog) {
  profile_file_ = profile_path(GetParam());
  start_slow();
  ASSERT_TRUE(profile_.turntable.watchdog) << "the profile has a watchdog";
  ChildProcess run(run_args("paper.toml"), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return completed_steps() >= 1 || !run.running(); }, 60s));
  ASSERT_TRUE(wait_for([&] { return sim_->any_axis_moving(); }, 20s));
  run.kill(SIGKILL);
  EXPECT_EQ(run.wait(), 128 + SIGKILL);
  EXPECT_NE(last_command(), "stop");  // nobody told it
  drivers::ModbusTurntable table(profile_);
  table.connect();
  // Within the watchdog's period (1 s) and a margin, the controller stops and faults itself.
  EXPECT_TRUE(wait_for([&] { return table.status().fault; }, 3000ms));
  EXPECT_EQ(table.status().fault_code, drivers::kWatchdogFaultCode);
  expect_table_at_rest();

  const ProcessResult listed = run_process(rig({"sessions"}));
  ASSERT_EQ(listed.status, 0) << listed.err;
  expect_session_interrupted("is gone");
}

INSTANTIATE_TEST_SUITE_P(EveryProfileWithAWatchdog, SigkillDuringRun,
                         ::testing::ValuesIn(kMatrixProfiles),
                         [](const auto& p) { return profile_suffix(p.param); });

// The link lost for good mid-move: the watchdog stops the table, and rig, unable to confirm a
// stop, says loudly that the table may still be moving and exits 3.
TEST_F(FaultMatrix, ALinkLostForGoodIsStoppedByTheWatchdogAndSaidLoudly) {
  start_slow();
  ChildProcess run(run_args("paper.toml"), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return completed_steps() >= 1 || !run.running(); }, 60s));
  ASSERT_TRUE(wait_for([&] { return sim_->any_axis_moving(); }, 20s));
  drivers::FaultSpec lost;
  lost.kind = drivers::FaultSpec::Kind::kDrop;
  lost.count = 100000000;  // every request from now on goes unanswered
  sim_->inject(lost);
  EXPECT_EQ(run.wait(), 3) << read_text(run_dir_ / "child.stderr");
  const std::string err = read_text(run_dir_ / "child.stderr");
  EXPECT_NE(err.find("MAY STILL BE MOVING"), std::string::npos) << err;
  expect_table_at_rest();
  const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
  EXPECT_EQ(reader.session(1).status, db::SessionStatus::kInterrupted);
  EXPECT_NE(reader.session(1).status_reason.value_or("").find("MAY STILL BE MOVING"),
            std::string::npos);
}

// The stop's first attempts dropped (the audit's drop@1000x10): rig keeps at it until the
// table confirms, instead of leaving it to finish its move.
TEST_F(FaultMatrix, AStopWhoseFirstAttemptsAreDroppedIsRetriedUntilConfirmed) {
  start_slow();
  ChildProcess run(run_args("paper.toml"), run_dir_.path());
  ASSERT_TRUE(wait_for([&] { return completed_steps() >= 1 || !run.running(); }, 60s));
  ASSERT_TRUE(wait_for([&] { return sim_->any_axis_moving(); }, 20s));
  drivers::FaultSpec dropped;
  dropped.kind = drivers::FaultSpec::Kind::kDrop;
  dropped.count = 10;
  sim_->inject(dropped);
  run.kill(SIGQUIT);  // at once: the stop is the next thing rig sends
  EXPECT_EQ(run.wait(), 131) << read_text(run_dir_ / "child.stderr");
  EXPECT_EQ(last_command(), "stop");
  expect_table_at_rest();
  expect_session_interrupted("SIGQUIT");
}

}  // namespace
}  // namespace rig::testing
