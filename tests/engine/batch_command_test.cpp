// `rig run PROC --sensors ...` and `rig resume` of a batch as a user runs them (issue 29): four
// sensors on the simulator over Modbus TCP on loopback, one unit id each.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "batch_profile.h"
#include "engine_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

const std::string kRig = RIG_BINARY;

class BatchCommand : public EngineOnSimulator {
 protected:
  void SetUp() override {
    std::ofstream(profile_file_) << batch_profile_text(drivers::load_default_profile().text, 4);
    SimDevice device;
    device.profile_file = profile_file_.string();
    start_simulator({}, drivers::default_truth(), device);
  }
  std::vector<std::string> rig(std::vector<std::string> args) const {
    std::vector<std::string> argv{kRig,
                                  "--db",
                                  db_file_.string(),
                                  "--rig",
                                  profile_file_.string(),
                                  "--endpoint",
                                  "127.0.0.1:" + std::to_string(sim_->port())};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::vector<std::string> run_args(const std::string& sensors) const {
    return rig({"run", std::string(RIG_PROCEDURES_DIR) + "/paper.toml", "--yes", "--time-scale",
                std::to_string(kSpeed), "--sensors", sensors});
  }
  size_t stored(int64_t session) const {
    try {
      const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
      return reader.steps(session).size();
    } catch (const std::exception&) {
      return 0;
    }
  }

  TempDir run_dir_;
  std::filesystem::path db_file_ = run_dir_ / "run.db";
  std::filesystem::path profile_file_ = run_dir_ / "batch.toml";
};

constexpr const char* kFour = "slot1=SN-A,slot2=SN-B,slot3=SN-C,slot4=SN-D";

TEST_F(BatchCommand, KilledMidBatchThenResumedLeavesEverySessionWholeAndNothingTwice) {
  {
    ChildProcess run(run_args(kFour), run_dir_.path());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (stored(4) < 5 && run.running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(run.running()) << read_text(run_dir_ / "child.stderr");
    run.kill(SIGKILL);
    EXPECT_EQ(run.wait(), 128 + SIGKILL);
    EXPECT_NE(read_text(run_dir_ / "child.stderr").find("batch 1: 4 sensors (sessions 1 2 3 4)"),
              std::string::npos)
        << read_text(run_dir_ / "child.stderr");
  }
  // The next command finds the dead run: every session of the batch is interrupted, not only
  // the one holding the lease.
  const ProcessResult listed = run_process(rig({"--json", "sessions"}));
  ASSERT_EQ(listed.status, 0) << listed.err;
  {
    // Every sensor's step of a window is committed together: all have as many.
    const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
    for (int64_t s = 1; s <= 4; ++s) {
      EXPECT_EQ(reader.session(s).status, db::SessionStatus::kInterrupted) << s;
      EXPECT_NE(reader.session(s).status_reason.value_or("").find("is gone"), std::string::npos);
    }
    const size_t n = reader.steps(1).size();
    EXPECT_GE(n, 5u);
    EXPECT_LT(n, 26u);
    for (int64_t s = 2; s <= 4; ++s) EXPECT_EQ(reader.steps(s).size(), n) << s;
  }
  // Resuming any member resumes the batch.
  const ProcessResult resumed =
      run_process(rig({"--json", "resume", "3", "--yes", "--time-scale", std::to_string(kSpeed)}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const json out = json::parse(resumed.out);
  EXPECT_EQ(out["batch"], 1);
  ASSERT_EQ(out["sensors"].size(), 4u);
  const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
  for (int64_t s = 1; s <= 4; ++s) {
    const auto steps = reader.steps(s);
    std::set<std::pair<std::string, std::string>> unique;
    for (const auto& step : steps) unique.emplace(step.phase, step.label);
    EXPECT_EQ(steps.size(), 26u) << s;
    EXPECT_EQ(unique.size(), steps.size()) << s;
    EXPECT_EQ(reader.session(s).status, db::SessionStatus::kCompleted) << s;
    const json& sensor = out["sensors"][static_cast<size_t>(s - 1)];
    EXPECT_EQ(sensor["session"], s);
    EXPECT_EQ(sensor["serial"], reader.session(s).sensor.value());
    ASSERT_FALSE(sensor["fit"].is_null()) << sensor;
    EXPECT_LT(sensor["fit"]["after_rms_nT"].get<double>(), 5.0) << sensor;
  }
  EXPECT_EQ(reader.batch(1).members.at(1).slot, "slot2");
}

TEST_F(BatchCommand, BadSensorListsAreRefusedBeforeAnythingIsWritten) {
  for (const auto& [sensors, says] : std::vector<std::pair<std::string, std::string>>{
           {"slot1=SN-A,slot9=SN-B", "no magnetometer 'slot9'"},
           {"slot1=SN-A,slot1=SN-B", "slot 'slot1' is given twice"},
           {"slot1=SN-A,slot2=SN-A", "serial 'SN-A' is given twice"},
           {"slot1=SN\x1b[2J", "control characters"},
           {"slot1", "is not SLOT=SERIAL"}}) {
    const ProcessResult r = run_process(run_args(sensors));
    EXPECT_EQ(r.status, 2) << sensors << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(db_file_));
}

TEST_F(BatchCommand, ASensorThatDoesNotAnswerBeforeTheRunIsSaidAndNothingIsWritten) {
  // slot3 (on a unit id of its own) answers nothing from the start; slot1 does.
  SimDevice device;
  device.profile_file = profile_file_.string();
  start_simulator({drivers::parse_fault("silence/slot3")}, drivers::default_truth(), device);
  const ProcessResult r = run_process(run_args("slot1=SN-A,slot3=SN-C"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("magnetometer slot3"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(db_file_));
}

}  // namespace
}  // namespace rig::testing
