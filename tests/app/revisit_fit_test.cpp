// `rig fit --drift revisits` on runs of a procedure that revisits one attitude (issue 28,
// item 3), on the simulator over Modbus TCP and with no reference magnetometer: on a drifting
// day the revisits' estimate takes the drift out of the paired and the attitude model
// measurably better than no correction; the revisits are no attitudes of the fit's; a stopped
// run resumes with its revisits.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/fit/session_fit.h"
#include "rig/app/run/run.h"
#include "rig/drivers/simulator.h"
#include "rig/procedures/revisits.h"
#include "sim_run.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

constexpr double kRevisitSpeed = 50.0;

class RevisitRun : public ::testing::Test {
 protected:
  // procedures/examples/NAME.toml with `[drift] revisit_every = every`, as a file of the test.
  std::string with_revisits(const std::string& name, int every) {
    std::ifstream in(std::string(RIG_PROCEDURES_DIR) + "/" + name + ".toml");
    std::stringstream text;
    text << in.rdbuf() << "\n[drift]\nrevisit_every = " << every << '\n';
    const auto path = dir_ / (name + "-revisits.toml");
    std::ofstream(path) << text.str();
    return path.string();
  }

  drivers::SimOptions sim(const drivers::LabDriftOptions& drift) {
    drivers::SimOptions options;
    options.profile = drivers::load_default_profile();  // no reference magnetometer
    options.speed = kRevisitSpeed;
    options.seed = 5;
    options.drift = drift;
    return options;
  }

  int64_t run(const std::string& file, const drivers::LabDriftOptions& drift) {
    const SimulatedRun r = run_on_simulator(store_, sim(drift), file);
    EXPECT_EQ(r.result.outcome.status, db::SessionStatus::kCompleted) << r.result.outcome.reason;
    return r.session;
  }

  SessionFit fit(int64_t id, DriftChoice drift, solver::Model model = solver::Model::kAffine) {
    FitRequest request;
    request.options.model = model;
    request.drift = drift;
    return fit_session(store_, id, request);
  }

  static double test_rms(const SessionFit& f) {
    EXPECT_TRUE(f.result.test_set);
    return f.result.test_set ? f.result.test_set->after.rms : 0.0;
  }

  static bool says(const solver::FitResult& r, const std::string& words) {
    for (const auto& w : r.warnings)
      if (w.find(words) != std::string::npos) return true;
    return false;
  }

  // A walk and a 40 nT lift of a minute: a revisit every 2 steps follows the walk, and the
  // readings between the two visits of each of the lift's edges are left out.
  static drivers::LabDriftOptions walk() {
    drivers::LabDriftOptions drift;
    drift.walk_nt_per_sqrt_min = 5.0;
    drift.disturbances.push_back({30.0, 60.0, Eigen::Vector3d(40.0, -20.0, 10.0)});
    return drift;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
};

TEST_F(RevisitRun, TheRevisitsTakeTheDriftOutOfThePairedFit) {
  const std::string file = with_revisits("sphere24", 2);
  const int64_t drifting = run(file, walk());
  const SessionFit corrected = fit(drifting, DriftChoice::kDefault);  // revisits: no reference
  const SessionFit uncorrected = fit(drifting, DriftChoice::kNone);
  EXPECT_TRUE(says(corrected.result, "drift: corrected by the revisits"));
  EXPECT_TRUE(says(corrected.result, "visits of '"));
  EXPECT_TRUE(says(uncorrected.result, "no correction was applied"));
  // The revisits are no attitudes of the fit's: 18 fit and 6 test readings, as without them
  // (less those of a jump's interval when corrected).
  EXPECT_EQ(uncorrected.result.fit_set.after.n, 18);
  EXPECT_EQ(uncorrected.result.test_set->after.n, 6);
  EXPECT_LE(corrected.result.fit_set.after.n, 18);
  EXPECT_GE(corrected.result.fit_set.after.n, 12);
  EXPECT_FALSE(uncorrected.pairs);  // the stored pairs hold the revisits: not the fit's
  for (const auto& r : corrected.result.readings)
    EXPECT_FALSE(procedures::parse_revisit_label(r.label)) << r.label;

  const int64_t still = run(file, {});
  const double with = test_rms(corrected);
  const double without = test_rms(uncorrected);
  const double clean = test_rms(fit(still, DriftChoice::kDefault));
  // Not yet within the noise of a still day (2.8 against 0.5 nT at seed 5): the field's move
  // while the carrier comes in is not seen by the revisits (revisit_drift.h).
  EXPECT_LT(with, 8.0 * clean + 1.0) << with << " vs still " << clean;
  EXPECT_GT(without, 2.0 * with) << without << " vs corrected " << with;
  const SessionFit quiet = fit(still, DriftChoice::kNone);
  EXPECT_LT((corrected.result.b - quiet.result.b).norm(),
            0.5 * (uncorrected.result.b - quiet.result.b).norm());
}

TEST_F(RevisitRun, TheRevisitsTakeTheDriftOutOfTheAttitudeModel) {
  const std::string file = with_revisits("attitude24", 2);
  const int64_t drifting = run(file, walk());
  const SessionFit corrected = fit(drifting, DriftChoice::kRevisits, solver::Model::kAttitude);
  const SessionFit uncorrected = fit(drifting, DriftChoice::kNone, solver::Model::kAttitude);
  EXPECT_TRUE(says(corrected.result, "drift: corrected by the revisits"));
  const double with = test_rms(corrected);
  const double without = test_rms(uncorrected);
  EXPECT_GT(without, 1.5 * with) << without << " vs corrected " << with;
}

TEST_F(RevisitRun, DriftRevisitsWithoutRevisitsIsRefused) {
  const int64_t id = run(std::string(RIG_PROCEDURES_DIR) + "/quick6.toml", {});
  EXPECT_THROW(fit(id, DriftChoice::kRevisits, solver::Model::kAttitude), std::invalid_argument);
  EXPECT_NO_THROW(fit(id, DriftChoice::kDefault, solver::Model::kAttitude));
}

// Records nothing; asks the run to stop once `stop_after` steps are stored.
class StopAfter final : public RunObserver {
 public:
  StopAfter(procedures::StopRequest* stop, int stop_after) : stop_(stop), left_(stop_after) {}
  void progress(const procedures::Progress& p) override {
    if (p.state == procedures::RunState::kStoring && --left_ == 0 && stop_) stop_->request();
  }
  void note(const std::string&) override {}

 private:
  procedures::StopRequest* stop_;
  int left_;
};

TEST_F(RevisitRun, AStoppedRunResumesWithItsRevisits) {
  drivers::SimOptions options = sim({});
  options.port = 0;
  drivers::Simulator simulator(options);
  simulator.start();
  drivers::RigProfile profile = options.profile;
  drivers::apply_endpoint(profile, "127.0.0.1:" + std::to_string(simulator.port()));
  const RunPlan plan = plan_run(with_revisits("quick6", 2), profile);
  const int64_t id = create_run_session(store_, plan, {});
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  StopAfter first(&stop, 4);  // two attitudes, the first revisit, a third attitude
  EXPECT_EQ(execute_run(store_, id, plan, {true, kRevisitSpeed}, op, stop, first).outcome.status,
            db::SessionStatus::kInterrupted);
  StopAfter second(nullptr, 0);
  const RunPlan again = plan_resume(store_, id, profile, false, second);
  procedures::StopRequest no_stop;
  const RunResult resumed =
      execute_run(store_, id, again, {true, kRevisitSpeed}, op, no_stop, second);
  EXPECT_EQ(resumed.outcome.status, db::SessionStatus::kCompleted);
  EXPECT_EQ(resumed.outcome.steps_already_done, 4);
  int revisits = 0;
  for (const auto& s : store_.steps(id)) {
    EXPECT_EQ(s.status, db::StepStatus::kCompleted) << s.label;
    if (procedures::parse_revisit_label(s.label)) ++revisits;
  }
  EXPECT_EQ(revisits, 3);  // after q2, q4 and q6
  ASSERT_TRUE(resumed.report);
  EXPECT_TRUE(says(resumed.report->fit.result, "drift: corrected by the revisits"));
}

}  // namespace
}  // namespace rig::app::testing
