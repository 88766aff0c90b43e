// `rig run` stopped by SIGTERM: exit 143, "terminated", and a resume command that works pasted.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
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

}  // namespace
}  // namespace rig::testing
