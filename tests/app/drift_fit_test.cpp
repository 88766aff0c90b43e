// `rig fit --drift` on a run whose lab field walked (issue 28, item 3): the paired model with
// the reference magnetometer's correction recovers what a still field gives, within the noise;
// without it the fit is measurably off, and says that the field moved.
#include <gtest/gtest.h>

#include "app_test_util.h"
#include "drift_run.h"
#include "rig/app/fit/session_fit.h"
#include "rig/app/run/run.h"
#include "rig/db/reference_samples.h"
#include "rig/drivers/simulator.h"
#include "sanitizers.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

class DriftingRun : public ::testing::Test {
 protected:
  // A paired run (the paper's procedure) on a simulator whose lab field walks and steps.
  int64_t run_paper(const drivers::LabDriftOptions& drift) { return run_procedure("paper", drift); }

  int64_t run_procedure(const std::string& name, const drivers::LabDriftOptions& drift) {
    return run_with_reference(store_, name, drift);
  }

  SessionFit fit(int64_t id, DriftChoice drift, solver::Model model = solver::Model::kAffine,
                 std::optional<solver::Model> compose = std::nullopt) {
    FitRequest request;
    request.options.model = model;
    request.drift = drift;
    request.compose = compose;
    return fit_session(store_, id, request);
  }

  // A strong walk and a 40 nT lift of a minute, early in the run.
  static drivers::LabDriftOptions walk_and_lift() {
    drivers::LabDriftOptions drift;
    drift.walk_nt_per_sqrt_min = 20.0;
    drift.disturbances.push_back({30.0, 60.0, Eigen::Vector3d(40.0, -20.0, 10.0)});
    return drift;
  }

  // The drifting day's fit with the correction within the noise of the still day's (a few nT of
  // test RMS from 1.5 nT samples); without it, measurably off (it carries the drift).
  // b only for the paired model: the attitude model's b moves with its estimate of the field
  // when the run began, which the simulator's walk before it (timing-dependent) moves.
  static void expect_recovered(const SessionFit& corrected, const SessionFit& uncorrected,
                               const SessionFit& quiet, bool compare_b = true) {
    ASSERT_TRUE(corrected.result.test_set && uncorrected.result.test_set && quiet.result.test_set);
    const double with = corrected.result.test_set->after.rms;
    const double without = uncorrected.result.test_set->after.rms;
    const double clean = quiet.result.test_set->after.rms;
    EXPECT_LT(with, 2.0 * clean + 1.0) << with << " vs still " << clean;
    EXPECT_GT(without, 2.0 * with) << without << " vs corrected " << with;
    if (!compare_b) return;
    EXPECT_LT((corrected.result.b - quiet.result.b).norm(),
              0.5 * (uncorrected.result.b - quiet.result.b).norm());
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
  expect_recovered(corrected, uncorrected, quiet);
}

// The attitude model through the lab field (the site's field plus the reference's variation at
// each reading's time): on a drifting day it recovers what the still day gives, within the
// noise; without the variation it is measurably off.
TEST_F(DriftingRun, TheAttitudeModelSeesTheLabFieldThroughTheReference) {
  const drivers::LabDriftOptions drift = walk_and_lift();
  const int64_t drifting = run_procedure("attitude24", drift);
  const SessionFit corrected = fit(drifting, DriftChoice::kDefault, solver::Model::kAttitude);
  const SessionFit uncorrected = fit(drifting, DriftChoice::kNone, solver::Model::kAttitude);
  EXPECT_TRUE(says(corrected.result, "drift: corrected by the reference magnetometer"));
  EXPECT_TRUE(says(uncorrected.result, "no correction was applied"));
  EXPECT_TRUE(says(corrected.result, "lab field at the run's start: estimated"));
  const int64_t still = run_procedure("attitude24", {});
  const SessionFit quiet = fit(still, DriftChoice::kDefault, solver::Model::kAttitude);
  expect_recovered(corrected, uncorrected, quiet, /*compare_b=*/false);
}

// The field moved before the run (since the site's survey; on the simulator, the walk between
// its power-on and the run's first reference sample, which a slow build makes minutes): here a
// 90 nT step from power-on, which the reference, logging variation only, cannot see. The field
// at the run's start is estimated with the fit, so it recovers what a still day gives.
TEST_F(DriftingRun, TheAttitudeModelEstimatesTheFieldAtTheRunsStart) {
  drivers::LabDriftOptions drift = walk_and_lift();
  drift.disturbances.push_back({0.0, 1e6, Eigen::Vector3d(-60.0, 60.0, 30.0)});
  const int64_t drifting = run_procedure("attitude24", drift);
  const SessionFit corrected = fit(drifting, DriftChoice::kDefault, solver::Model::kAttitude);
  const int64_t still = run_procedure("attitude24", {});
  const SessionFit quiet = fit(still, DriftChoice::kDefault, solver::Model::kAttitude);
  ASSERT_TRUE(corrected.result.test_set && quiet.result.test_set);
  const double with = corrected.result.test_set->after.rms;
  const double clean = quiet.result.test_set->after.rms;
  // With the site's field as the field then (the code before), 11.9 nT against 0.54 still
  // (rig fit --dry-run of the same runs by the CLI, seed 3); estimated, 0.37.
  EXPECT_LT(with, 1.5 * clean + 0.5) << with << " vs still " << clean;
}

// The scalar model (the site's total only) as the sensor's fit of a composition: each reading's
// total is |B + d(t)|.
TEST_F(DriftingRun, TheScalarModelSeesTheLabFieldsTotalThroughTheReference) {
#if RIG_UNDER_ASAN
  // The field's total when the run began is not known to the reference (it logs variation) nor
  // determined by the readings (it scales M without a residual, as |B| does the attitude
  // model's A): the walk before the first reference sample, which grows with ASan's slowdown,
  // scales M (it failed one ASan run in two, 56 against 94 nT).
  GTEST_SKIP() << "the walk before the first reference sample grows with ASan's slowdown";
#endif
  const drivers::LabDriftOptions drift = walk_and_lift();
  // sphere24: 18 fit attitudes, for the scalar model's 9 unknowns.
  const int64_t drifting = run_procedure("sphere24", drift);
  const int64_t still = run_procedure("sphere24", {});
  // The sensor's correction (M_s, b_s), in nT at the lab field's total: how far from the still
  // day's.
  const auto sensor = [&](int64_t id, DriftChoice choice) {
    const SessionFit f = fit(id, choice, solver::Model::kAffine, solver::Model::kScalar);
    EXPECT_TRUE(f.result.composition);
    return f.result.composition ? *f.result.composition : solver::Composition{};
  };
  const solver::Composition quiet = sensor(still, DriftChoice::kDefault);
  const auto off_nT = [&](const solver::Composition& c) {
    return (c.sensor_M - quiet.sensor_M).norm() * 48000.0 + (c.sensor_b - quiet.sensor_b).norm();
  };
  const double with = off_nT(sensor(drifting, DriftChoice::kDefault));
  const double without = off_nT(sensor(drifting, DriftChoice::kNone));
  EXPECT_GT(without, 2.0 * with) << without << " vs corrected " << with;
}

TEST_F(DriftingRun, DriftReferenceWithoutReferenceSamplesIsRefused) {
  const int64_t still = run_paper({});
  store_.database().execute("DELETE FROM reference_samples");
  EXPECT_THROW(fit(still, DriftChoice::kReference), std::invalid_argument);
  EXPECT_NO_THROW(fit(still, DriftChoice::kDefault));
}

}  // namespace
}  // namespace rig::app::testing
