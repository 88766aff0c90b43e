// The reference magnetometer logged through a run (issue 28, item 2): sampled before, during
// and after every step with its times, stored with the steps, kept logging on resume, and a
// reference that drops out leaves its gap stored as a gap and the steps in it marked.
#include "rig/procedures/reference_logging.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "engine_fixture.h"
#include "process.h"
#include "rig/db/reference_samples.h"

namespace rig::testing {
namespace {

// The default profile with tests/data/reference-magnetometer.toml appended, as a file.
std::string reference_rig_file(const TempDir& dir) {
  std::ifstream section(std::string(RIG_TEST_DATA_DIR) + "/reference-magnetometer.toml");
  std::stringstream text;
  text << drivers::load_default_profile().text << '\n' << section.rdbuf();
  const auto path = dir / "reference-rig.toml";
  std::ofstream(path) << text.str();
  return path.string();
}

class ReferenceOnSimulator : public EngineOnSimulator {
 protected:
  void SetUp() override {
    SimDevice device;
    device.profile_file = reference_rig_file(dir_);
    start_simulator({}, drivers::default_truth(), device);
    ASSERT_TRUE(profile_.reference);
  }

  // run() with the reference: the simulator's own, or another magnetometer.
  procedures::RunOutcome run_with_reference(
      int64_t session, const procedures::Plan& plan, const procedures::StopRequest& stop,
      drivers::Magnetometer& reference,
      std::function<void(const procedures::Progress&)> on_progress = {}) {
    auto turntable = drivers::make_turntable(profile_);
    auto magnetometer = drivers::make_magnetometer(profile_);
    auto fixture = drivers::make_fixture(profile_);
    procedures::RunOptions options;
    options.sampling = plan_sampling_;
    options.time_scale = speed_;
    options.on_progress = std::move(on_progress);
    options.reference_logging = {profile_.reference->period, profile_.reference->max_gap_s};
    procedures::UnattendedOperator op;
    procedures::RunEngine engine({.turntable = *turntable,
                                  .magnetometer = *magnetometer,
                                  .fixture = fixture.get(),
                                  .reference = &reference},
                                 store_, options, op, stop);
    return engine.run(session, procedures::run_phases(plan));
  }

  int64_t utc_us(const std::string& iso) {
    // "2026-12-20T02:05:01.123Z"
    std::tm tm{};
    std::istringstream in(iso);
    in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
    const int ms = std::stoi(iso.substr(20, 3));
    return static_cast<int64_t>(timegm(&tm)) * 1'000'000 + ms * 1000;
  }

  // `rig` as a process on `db` against the simulator, with the reference rig's profile.
  std::vector<std::string> rig_argv(const std::filesystem::path& db,
                                    const std::vector<std::string>& args) const {
    std::vector<std::string> argv{RIG_BINARY,
                                  "--db",
                                  db.string(),
                                  "--rig",
                                  reference_rig_file(dir_),
                                  "--endpoint",
                                  "127.0.0.1:" + std::to_string(sim_->port())};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  int reference_gap_events(int64_t session) {
    int n = 0;
    for (const auto& e : store_.events(session)) n += e.kind == procedures::kReferenceGapEvent;
    return n;
  }
};

TEST_F(ReferenceOnSimulator, IsSampledBeforeDuringAndAfterEveryStep) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  auto reference = drivers::make_reference_magnetometer(profile_);
  procedures::StopRequest stop;
  const auto outcome = run_with_reference(session, plan, stop, *reference);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  const auto samples = db::reference_samples(store_, session);
  const auto steps = store_.steps(session);
  ASSERT_FALSE(steps.empty());
  ASSERT_GT(samples.size(), 3 * steps.size());
  for (std::size_t i = 1; i < samples.size(); ++i)
    EXPECT_GT(samples[i].time_us, samples[i - 1].time_us);
  for (const auto& s : samples) {
    ASSERT_TRUE(s.field_nT);
    // The lab field where the reference stands (nothing drifts here), with its 0.2 nT noise.
    EXPECT_LT((*s.field_nT - drivers::default_truth().lab_field_nt).cwiseAbs().maxCoeff(), 2.0);
  }
  EXPECT_LT(samples.front().time_us, utc_us(*steps.front().started));
  EXPECT_GT(samples.back().time_us, utc_us(*steps.back().finished));
  for (const auto& step : steps) {
    const int64_t from = utc_us(*step.started), to = utc_us(*step.finished);
    int during = 0;
    for (const auto& s : samples) during += s.time_us >= from && s.time_us <= to;
    EXPECT_GE(during, 1) << step.phase << ' ' << step.label;
  }
  EXPECT_EQ(reference_gap_events(session), 0);
}

TEST_F(ReferenceOnSimulator, ResumeKeepsLogging) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  auto reference = drivers::make_reference_magnetometer(profile_);
  procedures::StopRequest stop;
  int stored = 0;
  auto outcome = run_with_reference(session, plan, stop, *reference, [&](const auto& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 2) stop.request();
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  const auto before = db::reference_samples(store_, session);
  ASSERT_FALSE(before.empty());
  const int64_t resumed_at = procedures::utc_now_us();
  auto again = drivers::make_reference_magnetometer(profile_);
  procedures::StopRequest no_stop;
  outcome = run_with_reference(session, plan, no_stop, *again);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted);
  const auto after = db::reference_samples(store_, session);
  int later = 0;
  for (const auto& s : after) later += s.time_us > resumed_at;
  EXPECT_EQ(after.size(), before.size() + static_cast<std::size_t>(later));
  EXPECT_GT(later, 3 * (outcome.steps_total - outcome.steps_already_done));
}

TEST_F(ReferenceOnSimulator, AReferenceThatDropsOutLeavesAGapAndMarksTheStepsInIt) {
  // The reference on a server of its own, stopped after the second step.
  drivers::SimOptions options;
  options.profile = profile_;
  options.port = 0;
  options.speed = speed_;
  auto reference_server = std::make_unique<drivers::Simulator>(options);
  reference_server->start();
  drivers::Connection link = profile_.connection;
  link.transport = drivers::TcpEndpoint{"127.0.0.1", reference_server->port()};
  link.response_timeout = std::chrono::milliseconds(50);
  link.retries = 0;
  drivers::ModbusMagnetometer reference(
      link, std::get<drivers::ModbusMagnetometerProfile>(profile_.reference->sensor.kind),
      "reference magnetometer");

  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  int stored = 0;
  const auto outcome = run_with_reference(session, plan, stop, reference, [&](const auto& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 2) reference_server.reset();
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  const auto samples = db::reference_samples(store_, session);
  ASSERT_FALSE(samples.empty());
  // One row says where the outage began; nothing after it is made up.
  EXPECT_FALSE(samples.back().field_nT);
  int failures = 0;
  for (const auto& s : samples) failures += !s.field_nT;
  EXPECT_EQ(failures, 1);
  // Every step from the third on was taken without the reference, and is marked so.
  const int steps = static_cast<int>(store_.steps(session).size());
  EXPECT_GE(reference_gap_events(session), steps - 3);
  EXPECT_LE(reference_gap_events(session), steps - 1);
}

// `rig run` killed with SIGKILL mid-run: every reference sample another process saw committed is
// still there after the next command finds the dead run and after `rig resume`, and every step
// committed has the reference's samples of its own sampling time (they commit in its
// transaction, not at the end of the run).
TEST_F(ReferenceOnSimulator, AKillNineLosesNoCommittedReferenceSample) {
  const auto db_file = dir_ / "killed.db";
  const auto rig = [&](std::vector<std::string> args) { return rig_argv(db_file, args); };
  const std::string speed = std::to_string(speed_);
  // What a reader sees committed: the reference's sample times and the steps.
  const auto committed = [&](std::set<int64_t>* times, std::size_t* steps) {
    try {
      const db::Store reader(db_file, db::Database::Mode::kReadOnly);
      for (const auto& r : db::reference_samples(reader, 1)) times->insert(r.time_us);
      *steps = reader.steps(1).size();
    } catch (const std::exception&) {  // not created yet, or no session 1 yet
    }
  };
  std::set<int64_t> seen;
  {
    ChildProcess run(rig({"run", std::string(RIG_PROCEDURES_DIR) + "/sphere24.toml", "--yes",
                          "--time-scale", speed}),
                     dir_.path());
    std::size_t steps = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (steps < 6 && run.running() && std::chrono::steady_clock::now() < deadline) {
      committed(&seen, &steps);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(run.running()) << read_text(dir_ / "child.stderr");
    run.kill(SIGKILL);
    EXPECT_EQ(run.wait(), 128 + SIGKILL);
  }
  ASSERT_FALSE(seen.empty());
  const auto still_there = [&](const char* when) {
    std::set<int64_t> now;
    std::size_t steps = 0;
    committed(&now, &steps);
    for (const int64_t t : seen) EXPECT_TRUE(now.count(t)) << when << ": sample at " << t;
  };
  // The next command finds the dead run and marks it interrupted.
  const ProcessResult listed = run_process(rig({"sessions"}));
  ASSERT_EQ(listed.status, 0) << listed.err;
  still_there("after the dead run was found");
  {
    const db::Store reader(db_file, db::Database::Mode::kReadOnly);
    ASSERT_EQ(reader.session(1).status, db::SessionStatus::kInterrupted);
    const auto samples = db::reference_samples(reader, 1);
    for (const auto& step : reader.steps(1)) {
      const int64_t from = utc_us(*step.started);
      const int64_t to = utc_us(step.finished.value_or(*step.started)) + 1000;  // ms text
      const auto in_step = std::count_if(samples.begin(), samples.end(), [&](const auto& r) {
        return r.field_nT && r.time_us >= from && r.time_us <= to;
      });
      EXPECT_GT(in_step, 0) << step.phase << " " << step.label;
    }
  }
  // The controller's watchdog stops and faults the table within its period after the kill
  // (whether that has passed yet depends on how slow this build is); the operator clears the
  // fault once it is there, as after any watchdog stop.
  {
    drivers::ModbusTurntable table(profile_);
    table.connect();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!table.status().fault && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(table.status().fault) << "the watchdog did not stop the table";
  }
  const ProcessResult reset = run_process(rig({"reset"}));
  ASSERT_EQ(reset.status, 0) << reset.err;
  const ProcessResult resumed = run_process(rig({"resume", "1", "--yes", "--time-scale", speed}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  still_there("after resume");
}

// On a drifting day `rig fit --drift none` says on stderr that the field moved more than the
// noise and no correction was applied; the corrected fit does not.
TEST_F(ReferenceOnSimulator, AFitWithoutTheCorrectionWarnsOnStderrThatTheFieldMoved) {
  SimDevice device;
  device.profile_file = reference_rig_file(dir_);
  device.drift.walk_nt_per_sqrt_min = 20.0;
  start_simulator({}, drivers::default_truth(), device);
  const auto db_file = dir_ / "drifting.db";
  const auto rig = [&](std::vector<std::string> args) {
    return run_process(rig_argv(db_file, args));
  };
  const ProcessResult run = rig({"run", std::string(RIG_PROCEDURES_DIR) + "/paper.toml", "--yes",
                                 "--time-scale", std::to_string(speed_)});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string warning = "no correction was applied";
  const ProcessResult uncorrected = rig({"fit", "1", "--dry-run", "--drift", "none"});
  ASSERT_EQ(uncorrected.status, 0) << uncorrected.err;
  EXPECT_NE(uncorrected.err.find("rig: warning: the field moved"), std::string::npos)
      << uncorrected.err;
  EXPECT_NE(uncorrected.err.find(warning), std::string::npos) << uncorrected.err;
  EXPECT_NE(uncorrected.out.find(warning), std::string::npos);  // and in the report
  const ProcessResult corrected = rig({"fit", "1", "--dry-run"});
  ASSERT_EQ(corrected.status, 0) << corrected.err;
  EXPECT_EQ(corrected.err.find(warning), std::string::npos) << corrected.err;
}

}  // namespace
}  // namespace rig::testing
