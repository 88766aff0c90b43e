// `rig run`, `rig resume` and `rig demo` as a user runs them, against an in-process simulator.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

const std::string kRig = RIG_BINARY;

class RunCommand : public EngineOnSimulator {
 protected:
  std::vector<std::string> rig(std::vector<std::string> args) const {
    std::vector<std::string> argv{kRig, "--db", db_file_.string(), "--endpoint",
                                  "127.0.0.1:" + std::to_string(sim_->port())};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::string proc_file(const std::string& name) const {
    return std::string(RIG_PROCEDURES_DIR) + "/" + name;
  }
  std::vector<std::string> run_args(const std::string& name) const {
    return rig({"run", proc_file(name), "--yes", "--time-scale", std::to_string(kSpeed)});
  }

  TempDir run_dir_;
  std::filesystem::path db_file_ = run_dir_ / "run.db";
};

// Steps of the session as (phase, label), read by a second connection while the run writes.
size_t stored_steps(const std::filesystem::path& db, int64_t session) {
  try {
    const db::Store reader(db, db::Database::Mode::kReadOnly);
    return reader.steps(session).size();
  } catch (const std::exception&) {
    return 0;  // not created yet
  }
}

TEST_F(RunCommand, RunFitsAtTheEndAndPrintsTheReport) {
  std::vector<std::string> args = run_args("paper.toml");
  args.insert(args.begin() + 1, "--json");
  const ProcessResult r = run_process(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const json report = json::parse(r.out);
  EXPECT_EQ(report["session"], 1);
  const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
  const auto session = reader.session(1);
  EXPECT_EQ(session.status, db::SessionStatus::kCompleted);
  ASSERT_TRUE(session.procedure);
  EXPECT_EQ(*session.procedure, read_text(proc_file("paper.toml")));
  ASSERT_TRUE(session.rig_profile);
  EXPECT_EQ(session.latest_fit, report["fit"].get<int64_t>());
  EXPECT_LT(report["result"]["fit_set"]["after"]["rms"].get<double>(), 10.0);
  // paper.toml composes the sensor's own calibration, from the profile's [site] field.
  ASSERT_TRUE(report["result"]["composition"].is_object()) << report.dump(2);
  EXPECT_LT(report["result"]["composition"]["stages"][3]["fit"]["rms"].get<double>(), 3.0);

  // A re-fit with another model leaves the procedure's compose behind instead of refusing.
  const ProcessResult refit = run_process({kRig, "--db", db_file_.string(), "--json", "fit", "1",
                                           "--model", "attitude"});
  ASSERT_EQ(refit.status, 0) << refit.err;
  const json attitude = json::parse(refit.out);
  EXPECT_EQ(attitude["result"]["model"], "attitude");
  EXPECT_TRUE(attitude["result"]["composition"].is_null());
}

TEST_F(RunCommand, KilledMidPhaseThenResumedLosesAndDuplicatesNothing) {
  {
    ChildProcess run(run_args("paper.toml"), run_dir_.path());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (stored_steps(db_file_, 1) < 5 && run.running() &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(run.running()) << read_text(run_dir_ / "child.stderr");
    // While the run is alive, nobody else may take the session over, not even with --force.
    for (const bool force : {false, true}) {
      auto args = rig({"resume", "1", "--yes"});
      if (force) args.push_back("--force");
      const ProcessResult stolen = run_process(args);
      EXPECT_EQ(stolen.status, 2) << stolen.err;
      EXPECT_NE(stolen.err.find("is being run by pid"), std::string::npos) << stolen.err;
    }
    EXPECT_TRUE(run.running());
    run.kill(SIGKILL);
    EXPECT_EQ(run.wait(), 128 + SIGKILL);
  }
  // The next command finds the dead run and says so.
  const ProcessResult listed = run_process(rig({"--json", "sessions"}));
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_NE(listed.out.find("\"interrupted\""), std::string::npos) << listed.out;
  {
    const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
    const auto reason = reader.session(1).status_reason.value_or("");
    EXPECT_NE(reason.find("is gone"), std::string::npos) << reason;
  }
  const size_t before_resume = stored_steps(db_file_, 1);
  EXPECT_GE(before_resume, 5u);
  EXPECT_LT(before_resume, 26u);

  std::vector<std::string> resume =
      rig({"--json", "resume", "1", "--yes", "--time-scale", std::to_string(kSpeed)});
  const ProcessResult resumed = run_process(resume);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const json report = json::parse(resumed.out);

  const db::Store reader(db_file_, db::Database::Mode::kReadOnly);
  const auto steps = reader.steps(1);
  std::set<std::pair<std::string, std::string>> unique;
  for (const auto& s : steps) unique.emplace(s.phase, s.label);
  EXPECT_EQ(steps.size(), 26u);
  EXPECT_EQ(unique.size(), steps.size());
  EXPECT_EQ(reader.session(1).status, db::SessionStatus::kCompleted);

  // The same calibration uninterrupted agrees within the noise.
  const ProcessResult whole = run_process([&] {
    auto a = run_args("paper.toml");
    a.insert(a.begin() + 1, "--json");
    return a;
  }());
  ASSERT_EQ(whole.status, 0) << whole.err;
  const json reference = json::parse(whole.out);
  // Two independent noisy calibrations of the same sensor: each parameter agrees within
  // 5 standard errors of the difference (the errors rest on only 12 degrees of freedom, so
  // their ratio is Student-t with heavy tails: 5 keeps a false alarm below 0.5 % a run).
  const json& resumed_parameters = report["result"]["parameters"];
  const json& whole_parameters = reference["result"]["parameters"];
  ASSERT_EQ(resumed_parameters.size(), 12u);
  for (size_t k = 0; k < resumed_parameters.size(); ++k) {
    const double se = std::hypot(resumed_parameters[k]["std_error"].get<double>(),
                                 whole_parameters[k]["std_error"].get<double>());
    EXPECT_NEAR(resumed_parameters[k]["value"].get<double>(),
                whole_parameters[k]["value"].get<double>(), 5 * se)
        << resumed_parameters[k]["name"];
  }
}

TEST_F(RunCommand, ResumeRefusesAChangedProfileUnlessForced) {
  std::vector<std::string> args = run_args("quick6.toml");
  ASSERT_EQ(run_process(args).status, 0);
  // A completed session is not resumable at all.
  EXPECT_EQ(run_process(rig({"resume", "1", "--yes"})).status, 2);

  auto changed = read_text(drivers::default_profile_path());
  changed += "\n# a comment makes it another profile text\n";
  const auto changed_file = run_dir_ / "changed.toml";
  write_text(changed_file, changed);
  {
    db::Store store(db_file_);
    store.set_session_status(1, db::SessionStatus::kInterrupted, std::string("test"));
  }
  auto refused = rig({"resume", "1", "--yes", "--time-scale", std::to_string(kSpeed)});
  refused.insert(refused.begin() + 1, {"--rig", changed_file.string()});
  const ProcessResult r = run_process(refused);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("differs"), std::string::npos) << r.err;
  refused.push_back("--force");
  EXPECT_EQ(run_process(refused).status, 0);
}

TEST_F(RunCommand, PromptWithoutATerminalOrYesIsRefusedBeforeAnythingMoves) {
  // The paper's procedure with the operator, not the fixture, handling the carrier.
  std::string text = read_text(proc_file("paper.toml"));
  const std::string fixture_line = "fixture = { carrier = true }";
  const auto at = text.find(fixture_line);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, fixture_line.size(), "prompt = \"Mount the iron block next to the sensor.\"");
  const auto prompted = run_dir_ / "prompted.toml";
  write_text(prompted, text);
  const ProcessResult r = run_process(rig({"run", prompted.string()}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--yes"), std::string::npos) << r.err;
  EXPECT_EQ(stored_steps(db_file_, 1), 0u);
}

TEST_F(RunCommand, DemoShowsThousandsBeforeAndTheNoiseAfter) {
  const ProcessResult r = run_process({kRig, "--json", "demo", "--speed", "40"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json report = json::parse(r.out);
  EXPECT_GT(report["result"]["fit_set"]["before"]["max_abs"].get<double>(), 1000.0);
  EXPECT_LT(report["result"]["fit_set"]["after"]["rms"].get<double>(), 5.0);
  EXPECT_LT(report["result"]["test_set"]["after"]["rms"].get<double>(), 10.0);
}

}  // namespace
}  // namespace rig::testing
