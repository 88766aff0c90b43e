// `rig fit --drift` on a run whose lab field walked (issue 28, item 3): the paired model with
// the reference magnetometer's correction recovers what a still field gives, within the noise;
// without it the fit is measurably off, and says that the field moved.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/fit/session_fit.h"
#include "rig/app/run/run.h"
#include "rig/db/reference_samples.h"
#include "rig/drivers/simulator.h"
#include "sim_run.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

constexpr double kDriftSpeed = 50.0;

// The default profile with tests/data/reference-magnetometer.toml appended.
drivers::RigProfile reference_rig() {
  std::ifstream section(std::string(RIG_TEST_DATA_DIR) + "/reference-magnetometer.toml");
  std::stringstream text;
  text << drivers::load_default_profile().text << '\n' << section.rdbuf();
  return drivers::parse_profile(text.str(), "reference-rig.toml");
}

class DriftingRun : public ::testing::Test {
 protected:
  // A paired run (the paper's procedure) on a simulator whose lab field walks and steps.
  int64_t run_paper(const drivers::LabDriftOptions& drift) {
    drivers::SimOptions options;
    options.profile = reference_rig();
    options.speed = kDriftSpeed;
    options.seed = 3;
    options.drift = drift;
    const SimulatedRun run =
        run_on_simulator(store_, options, std::string(RIG_PROCEDURES_DIR) + "/paper.toml");
    EXPECT_EQ(run.result.outcome.status, db::SessionStatus::kCompleted)
        << run.result.outcome.reason;
    return run.session;
  }

  SessionFit fit(int64_t id, DriftChoice drift) {
    FitRequest request;
    request.options.model = solver::Model::kAffine;
    request.drift = drift;
    return fit_session(store_, id, request);
  }

  static bool says(const solver::FitResult& r, const std::string& words) {
    for (const auto& w : r.warnings)
      if (w.find(words) != std::string::npos) return true;
    return false;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
};

TEST_F(DriftingRun, TheReferenceTakesTheDriftOutOfThePairedFit) {
  drivers::LabDriftOptions drift;
  // A strong walk, so that its minutes between the two phases stand out of 1.5 nT samples.
  drift.walk_nt_per_sqrt_min = 20.0;
  const int64_t drifting = run_paper(drift);
  ASSERT_GT(db::reference_samples(store_, drifting).size(), 100u);

  const SessionFit corrected = fit(drifting, DriftChoice::kDefault);
  const SessionFit uncorrected = fit(drifting, DriftChoice::kNone);
  EXPECT_FALSE(corrected.pairs);  // corrected pairs are not the stored ones
  EXPECT_TRUE(uncorrected.pairs);
  EXPECT_TRUE(says(corrected.result, "drift: corrected by the reference magnetometer"));
  EXPECT_TRUE(says(uncorrected.result, "no correction was applied"));

  const int64_t still = run_paper({});
  const SessionFit quiet = fit(still, DriftChoice::kDefault);
  ASSERT_TRUE(corrected.result.test_set && uncorrected.result.test_set && quiet.result.test_set);
  const double with = corrected.result.test_set->after.rms;
  const double without = uncorrected.result.test_set->after.rms;
  const double clean = quiet.result.test_set->after.rms;
  // Within the noise of the still day's fit (a few nT of test RMS from 1.5 nT samples); the
  // uncorrected one carries the walk between the two phases.
  EXPECT_LT(with, 2.0 * clean + 1.0) << with << " vs still " << clean;
  EXPECT_GT(without, 2.0 * with) << without << " vs corrected " << with;
  EXPECT_LT((corrected.result.b - quiet.result.b).norm(),
            0.5 * (uncorrected.result.b - quiet.result.b).norm());
}

TEST_F(DriftingRun, DriftReferenceWithoutReferenceSamplesIsRefused) {
  const int64_t still = run_paper({});
  store_.database().execute("DELETE FROM reference_samples");
  EXPECT_THROW(fit(still, DriftChoice::kReference), std::invalid_argument);
  EXPECT_NO_THROW(fit(still, DriftChoice::kDefault));
}

}  // namespace
}  // namespace rig::app::testing
