// `rig run` stopped by SIGTERM: exit 143, "terminated", and a resume command that works pasted.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

const std::string kRig = RIG_BINARY;

size_t completed_steps(const std::filesystem::path& db, int64_t session) {
  try {
    const db::Store reader(db, db::Database::Mode::kReadOnly);
    size_t n = 0;
    for (const auto& step : reader.steps(session)) n += step.status == db::StepStatus::kCompleted;
    return n;
  } catch (const std::exception&) {
    return 0;  // not created yet
  }
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

class RunSignals : public EngineOnSimulator {
 protected:
  TempDir dir_;
  std::filesystem::path db_ = dir_ / "run.db";
};

TEST_F(RunSignals, SigtermExits143AndThePrintedResumeCommandFinishesTheRun) {
  const std::string endpoint_ = "127.0.0.1:" + std::to_string(sim_->port());
  const std::string scale = "40";
  const std::string procedure = std::string(RIG_PROCEDURES_DIR) + "/paper.toml";
  std::string err;
  {
    ChildProcess run({kRig, "run", procedure, "--db", db_.string(), "--endpoint", endpoint_,
                      "--yes", "--time-scale", scale},
                     dir_.path());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (completed_steps(db_, 1) < 3 && run.running() &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(run.running()) << read_text(dir_ / "child.stderr");
    run.kill(SIGTERM);
    EXPECT_EQ(run.wait(), 143);
    err = read_text(dir_ / "child.stderr");
  }
  EXPECT_NE(err.find("(terminated (SIGTERM))"), std::string::npos) << err;
  const std::string marker = "continue with: ";
  const auto at = err.find(marker);
  ASSERT_NE(at, std::string::npos) << err;
  const std::string hint = err.substr(at + marker.size(), err.find('\n', at) - at - marker.size());
  EXPECT_EQ(hint, "rig resume 1 --db " + db_.string() + " --endpoint " + endpoint_ +
                      " --time-scale " + scale + " --yes");

  // Pasted as printed, from another folder: it finds the same database and finishes.
  std::vector<std::string> argv = words(hint);
  argv[0] = kRig;
  const ProcessResult resumed = run_process(argv);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(completed_steps(db_, 1), 26u);
}

// Issue 24, finding 10: SIGTERM while `rig run` reads its procedure, connects to the rig and
// makes the session (the first half second or so) ends it with 143, as later in the run, not
// by the signal's default action.
TEST_F(RunSignals, SigtermBeforeTheFirstMoveExits143) {
  const std::string endpoint = "127.0.0.1:" + std::to_string(sim_->port());
  const std::string procedure = std::string(RIG_PROCEDURES_DIR) + "/paper.toml";
  for (const int delay_ms : {80, 200, 350}) {
    TempDir dir;
    ChildProcess run({kRig, "run", procedure, "--db", (dir / "run.db").string(), "--endpoint",
                      endpoint, "--yes", "--time-scale", "40"},
                     dir.path());
    // From when it runs rig (not the test's fork still becoming it): /proc names the binary.
    const std::string exe = "/proc/" + std::to_string(run.pid()) + "/exe";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    std::error_code ec;
    const auto rig = std::filesystem::canonical(kRig);
    while (std::filesystem::read_symlink(exe, ec) != rig &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    run.kill(SIGTERM);
    EXPECT_EQ(run.wait(), 143) << delay_ms << " ms: " << read_text(dir / "child.stderr");
    EXPECT_FALSE(run.signaled()) << delay_ms << " ms: ended by the signal itself";
    EXPECT_NE(read_text(dir / "child.stderr").find("SIGTERM"), std::string::npos)
        << delay_ms << " ms: " << read_text(dir / "child.stderr");
  }
}

// Issue 24, finding 5: another program holding the database's write lock longer than SQLite's
// usual 5 s (a `rig import` suspended with Ctrl-Z) makes the run wait, the table at rest, as
// long as the procedure's database_wait_s, saying so; then it goes on and completes.
TEST_F(RunSignals, ARunWaitsForAnotherWritersLockAsLongAsItsProcedureAllows) {
  const std::string endpoint = "127.0.0.1:" + std::to_string(sim_->port());
  const auto procedure = dir_ / "paper-wait.toml";
  write_text(procedure,
             "database_wait_s = 30\n" + read_text(std::string(RIG_PROCEDURES_DIR) + "/paper.toml"));
  ChildProcess run({kRig, "run", procedure.string(), "--db", db_.string(), "--endpoint", endpoint,
                    "--yes", "--time-scale", "40"},
                   dir_.path());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (completed_steps(db_, 1) < 1 && run.running() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(run.running()) << read_text(dir_ / "child.stderr");
  {
    db::Database other(db_);
    other.execute("BEGIN IMMEDIATE");  // the write lock, held as a suspended import holds it
    std::this_thread::sleep_for(std::chrono::seconds(8));
    EXPECT_LT(completed_steps(db_, 1), 26u);  // it waited: nothing committed meanwhile
    other.execute("COMMIT");
  }
  EXPECT_EQ(run.wait(), 0) << read_text(dir_ / "child.stderr");
  const std::string err = read_text(dir_ / "child.stderr");
  EXPECT_NE(err.find("waiting for the database: another program holds its write lock"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("of at most 30 s"), std::string::npos) << err;
  EXPECT_EQ(completed_steps(db_, 1), 26u);
}

// Polls `file` until it holds `text`; how long that took, or nullopt after `limit`.
std::optional<std::chrono::milliseconds> time_until_written(const std::filesystem::path& file,
                                                            const std::string& text,
                                                            std::chrono::milliseconds limit) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < limit) {
    if (read_text(file).find(text) != std::string::npos)
      return std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::steady_clock::now() - start);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

bool has_event(const std::filesystem::path& db, const std::string& kind) {
  try {
    const db::Store reader(db, db::Database::Mode::kReadOnly);
    for (const auto& e : reader.events(1))
      if (e.kind == kind) return true;
  } catch (const std::exception&) {
  }
  return false;
}

// Issue 26, finding 2: Ctrl-C is answered at once from whatever the run waits on, not after
// the move (up to 34 s before). A generous bound: the point is not waiting for the move.
constexpr std::chrono::milliseconds kAnswerBound{500};

// On the rig's own clock (speed 1): a 170-degree move takes about 7 s.
class CtrlC : public RunSignals {
 protected:
  void SetUp() override {
    drivers::MagneticTruth truth = drivers::default_truth();
    truth.start_attitude_deg = start_;
    SimDevice device;
    device.speed = 1;
    start_simulator({}, truth, device);
    // The first step 170 degrees away; the model's other three near it.
    std::string text =
        "name = \"far\"\n[[phase]]\nname = \"reference\"\n"
        "[sampling]\nsamples = 3\nrate_hz = 10.0\nsettle_s = 0.2\n"
        "[fit]\nmodel = \"attitude\"\n";
    int n = 0;
    for (const char* tilts : {"gamma = 0.0\ntheta = 0.0", "gamma = 30.0\ntheta = 0.0",
                              "gamma = 0.0\ntheta = 30.0", "gamma = -30.0\ntheta = 0.0"})
      text +=
          "[[attitude]]\nlabel = \"a" + std::to_string(++n) + "\"\nphi = 170.0\n" + tilts + "\n";
    write_text(procedure_, text);
  }
  ChildProcess start_run() {
    return ChildProcess({kRig, "run", procedure_.string(), "--db", db_.string(), "--endpoint",
                         "127.0.0.1:" + std::to_string(sim_->port()), "--yes"},
                        dir_.path());
  }
  std::array<double, 3> start_{0.0, 0.0, 0.0};
  std::filesystem::path procedure_ = dir_ / "far.toml";
  std::filesystem::path err_ = dir_ / "child.stderr";
};

TEST_F(CtrlC, DuringAMoveIsAnsweredAtOnceAndTheSecondStopsTheTableNow) {
  ChildProcess run = start_run();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!has_event(db_, "homed") && run.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(run.running()) << read_text(err_);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the 7 s move
  ASSERT_TRUE(sim_->any_axis_moving());
  run.kill(SIGINT);
  const auto first = time_until_written(err_, "stopping after this step (Ctrl-C again to stop now)",
                                        std::chrono::seconds(10));
  ASSERT_TRUE(first) << read_text(err_);
  EXPECT_LT(*first, kAnswerBound) << read_text(err_);
  EXPECT_TRUE(sim_->any_axis_moving());  // the step goes on

  run.kill(SIGINT);
  const auto second = time_until_written(err_, "stopping now", std::chrono::seconds(10));
  ASSERT_TRUE(second) << read_text(err_);
  EXPECT_LT(*second, kAnswerBound) << read_text(err_);
  EXPECT_EQ(run.wait(), 130) << read_text(err_);
  EXPECT_FALSE(sim_->any_axis_moving());  // stopped, not left to finish the move
  EXPECT_EQ(completed_steps(db_, 1), 0u);
}

class CtrlCWhileHoming : public CtrlC {
 protected:
  void SetUp() override {
    start_ = {170.0, 0.0, 0.0};  // homing the short way still takes about 12 s
    CtrlC::SetUp();
  }
};

TEST_F(CtrlCWhileHoming, StopsHomingAtOnce) {
  ChildProcess run = start_run();
  ASSERT_TRUE(time_until_written(err_, "homing", std::chrono::seconds(20))) << read_text(err_);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(sim_->any_axis_moving());
  const auto sent = std::chrono::steady_clock::now();
  run.kill(SIGINT);
  const auto answer = time_until_written(err_, "stopping now (homing, no step under way)",
                                         std::chrono::seconds(20));
  ASSERT_TRUE(answer) << read_text(err_);
  EXPECT_LT(*answer, kAnswerBound) << read_text(err_);
  EXPECT_EQ(run.wait(), 130) << read_text(err_);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::seconds(5));
  EXPECT_FALSE(sim_->any_axis_moving());
  EXPECT_NE(read_text(err_).find("while homing"), std::string::npos) << read_text(err_);
}

}  // namespace
}  // namespace rig::testing
