// The attitude model with the lab field at the run's start estimated (issue 28): readings
// that saw a field tens of nT off the site's (the walk before the run's first reference
// sample), with the variation since then known, are fitted to the noise, and the estimate is
// the true field's direction; fitted with the site's field they are not.
#include <gtest/gtest.h>

#include <random>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::kSiteField_nT;
using testing::random_attitude;
using testing::realistic_truth;
using testing::rotation;

struct DriftedRun {
  std::vector<OrientedReading> readings;
  Vec3 start_field_nT;  // the truth: the field when the variation began
};

// 30 readings (24 fit, 6 test) of a sensor at random attitudes in a field that had moved by
// `moved` before the run and walks by a known variation through it; 1 nT of noise.
DriftedRun drifted_run(const Vec3& moved) {
  std::mt19937 rng(28);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::normal_distribution<double> walk(0.0, 3.0);
  const testing::Truth truth = realistic_truth();
  DriftedRun run{{}, kSiteField_nT + moved};
  Vec3 variation = Vec3::Zero();
  for (int i = 0; i < 30; ++i) {
    OrientedReading r;
    r.label = "a" + std::to_string(i);
    r.set = i < 24 ? ReadingSet::kFit : ReadingSet::kTest;
    r.attitude = random_attitude(rng);
    r.rotation = rotation(r.attitude);
    variation += Vec3(walk(rng), walk(rng), walk(rng));
    r.lab_variation_nT = variation;
    const Vec3 F = r.rotation.transpose() * (run.start_field_nT + variation);
    r.measured_nT = truth.A * F + truth.b + Vec3(noise(rng), noise(rng), noise(rng));
    run.readings.push_back(r);
  }
  return run;
}

FitOptions site_options() {
  FitOptions options;
  options.model = Model::kAttitude;
  options.lab_field = LabField{kSiteField_nT, Vec3::Zero(), "the site"};
  return options;
}

TEST(AttitudeFromStart, EstimatesTheFieldsDirectionWhenTheRunBegan) {
  // 40 nT across the field (a turn of 0.05 degrees) and 10 nT along it.
  const Vec3 across = kSiteField_nT.cross(Vec3::UnitY()).normalized() * 40.0;
  const Vec3 along = kSiteField_nT.normalized() * 10.0;
  const DriftedRun run = drifted_run(across + along);
  const FitResult site = fit_attitude(run.readings, site_options(), "+z,+y,+x");
  const FitResult start = fit_attitude_from_start(run.readings, site_options(), "+z,+y,+x");
  ASSERT_TRUE(site.test_set && start.test_set && start.attitude);
  // The truth's direction at the site's magnitude (|B| only scales A).
  const Vec3 expected = run.start_field_nT.normalized() * kSiteField_nT.norm();
  EXPECT_LT((start.attitude->lab_field.field_nT - expected).norm(), 1.0)
      << start.attitude->lab_field.field_nT.transpose();
  EXPECT_LT(start.test_set->after.rms, 2.0) << "1 nT noise";
  EXPECT_GT(site.test_set->after.rms, 3.0 * start.test_set->after.rms)
      << site.test_set->after.rms << " with the site's field";
  bool noted = false;
  for (const auto& w : start.warnings) noted = noted || w.find("the run's start") != w.npos;
  EXPECT_TRUE(noted);
}

TEST(AttitudeFromStart, LeavesTheSitesFieldWhenItWasTheFieldThen) {
  const DriftedRun run = drifted_run(Vec3::Zero());
  const FitResult start = fit_attitude_from_start(run.readings, site_options(), "+z,+y,+x");
  ASSERT_TRUE(start.attitude);
  EXPECT_LT((start.attitude->lab_field.field_nT - kSiteField_nT).norm(), 1.0);
}

}  // namespace
}  // namespace rig::solver
