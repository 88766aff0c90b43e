// Robust losses: two of 30 readings corrupted by 2500 nT on one axis, at a fixed scale and at
// the default (automatic) one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::parameter;
using testing::Simulation;

constexpr std::size_t kCorrupted[] = {7, 19};

std::vector<ReadingPair> clean_readings() { return testing::simulate(Simulation{}, 30, 0, 21); }

std::vector<ReadingPair> corrupted_readings() {
  std::vector<ReadingPair> readings = clean_readings();
  readings[kCorrupted[0]].measured_nT.x() += 2500;
  readings[kCorrupted[1]].measured_nT.z() -= 2500;
  return readings;
}

// The l2 fit of the 28 good readings: what a robust fit of all 30 should come close to.
FitResult clean_l2_fit() {
  std::vector<ReadingPair> readings = clean_readings();
  readings.erase(readings.begin() + kCorrupted[1]);
  readings.erase(readings.begin() + kCorrupted[0]);
  return fit(readings, FitOptions{});
}

FitResult robust_fit(Loss loss) {
  FitOptions options;
  options.loss = loss;
  options.loss_scale_nT = 30;  // 3 sigma of the 10 nT noise
  return fit(corrupted_readings(), options);
}

void expect_flags_exactly_the_corrupted(const FitResult& result) {
  std::vector<std::string> flagged = result.outliers;
  std::sort(flagged.begin(), flagged.end());
  EXPECT_EQ(flagged, (std::vector<std::string>{"f19", "f7"}));
  for (std::size_t i = 0; i < result.readings.size(); ++i) {
    const bool corrupted = i == kCorrupted[0] || i == kCorrupted[1];
    EXPECT_EQ(result.readings[i].outlier, corrupted) << result.readings[i].label;
  }
}

// Every parameter within `fraction` of the clean fit's standard error of it.
void expect_matches_clean_fit(const FitResult& result, double fraction) {
  const FitResult clean = clean_l2_fit();
  double worst = 0;
  std::string worst_name;
  for (const Parameter& p : clean.parameters) {
    const double ratio = std::abs(parameter(result, p.name).value - p.value) / p.std_error;
    if (ratio > worst) {
      worst = ratio;
      worst_name = p.name;
    }
  }
  EXPECT_LT(worst, fraction) << "largest difference: " << worst_name << ", " << worst
                             << " standard errors";
}

TEST(RobustFit, HuberFlagsExactlyTheCorruptedReadings) {
  expect_flags_exactly_the_corrupted(robust_fit(Loss::kHuber));
}

TEST(RobustFit, CauchyFlagsExactlyTheCorruptedReadings) {
  expect_flags_exactly_the_corrupted(robust_fit(Loss::kCauchy));
}

TEST(RobustFit, HuberMatchesTheCleanL2Fit) {
  // Huber bounds each outlier's pull to that of a reading with a 30 nT residual (the scale),
  // against 2500 nT under l2: the shift stays inside one standard error of the clean fit
  // (0.76 of one, in A32, with this seed), where l2 moves b1 by more than three.
  const FitResult result = robust_fit(Loss::kHuber);
  expect_matches_clean_fit(result, 1.0);
  EXPECT_NE(result.summary.algorithm.find("IRLS"), std::string::npos);
}

TEST(RobustFit, CauchyMatchesTheCleanL2Fit) {
  // Cauchy's pull decays as a^2 / |r| (~0.4 nT here); what difference remains (0.24 of a
  // standard error with this seed) is its down-weighting of clean readings beyond the scale.
  expect_matches_clean_fit(robust_fit(Loss::kCauchy), 0.5);
}

TEST(RobustFit, L2IsPulledByTheCorruptedReadings) {
  // The contrast that makes the two tests above meaningful.
  const FitResult result = fit(corrupted_readings(), FitOptions{});
  const FitResult clean = clean_l2_fit();
  EXPECT_GT(std::abs(parameter(result, "b1").value - parameter(clean, "b1").value),
            3 * parameter(clean, "b1").std_error);
}

// ---- The default settings: the automatic loss scale ----
//
// As the user's session of issue 12: 30 readings of a known affine distortion with 5 nT noise
// per axis, two of them off by 2500 nT. At the old fixed default of 100 nT, Huber flags the two
// but leaves the good readings at 1.6 times the RMS of an l2 fit without them (each outlier
// still pulls as a 100 nT residual does); the automatic scale is ~8 nT, and the pull is gone.

constexpr double kDefaultsNoise_nT = 5.0;

std::vector<ReadingPair> defaults_clean_readings() {
  Simulation sim;
  sim.noise_nT = kDefaultsNoise_nT;
  return testing::simulate(sim, 30, 0, 5);
}

std::vector<ReadingPair> defaults_corrupted_readings() {
  std::vector<ReadingPair> readings = defaults_clean_readings();
  readings[kCorrupted[0]].measured_nT.x() += 2500;
  readings[kCorrupted[1]].measured_nT.z() -= 2500;
  return readings;
}

// RMS of the after errors of the readings that were not corrupted.
double good_readings_rms(const FitResult& result) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < result.readings.size(); ++i) {
    if (i == kCorrupted[0] || i == kCorrupted[1]) continue;
    sum += result.readings[i].after_nT * result.readings[i].after_nT;
    ++n;
  }
  return std::sqrt(sum / n);
}

double clean_l2_rms() {
  std::vector<ReadingPair> readings = defaults_clean_readings();
  readings.erase(readings.begin() + kCorrupted[1]);
  readings.erase(readings.begin() + kCorrupted[0]);
  return fit(readings, FitOptions{}).fit_set.after.rms;
}

FitResult default_robust_fit(Loss loss) {
  FitOptions options;  // nothing but the loss: the scale is automatic
  options.loss = loss;
  return fit(defaults_corrupted_readings(), options);
}

TEST(RobustFit, HuberAtTheDefaultScaleMatchesTheCleanL2Fit) {
  const FitResult result = default_robust_fit(Loss::kHuber);
  EXPECT_LT(good_readings_rms(result), 1.10 * clean_l2_rms());
  expect_flags_exactly_the_corrupted(result);
  EXPECT_TRUE(result.loss_scale_auto);
  // a = 1.628 sigma (95 % efficiency for a 3-vector residual), sigma ~ the 5 nT noise; the
  // median of 30 residuals is known to ~20 %.
  EXPECT_NEAR(result.loss_scale_nT, 1.628 * kDefaultsNoise_nT, 0.3 * 1.628 * kDefaultsNoise_nT);
  EXPECT_NE(result.summary.algorithm.find("re-estimated"), std::string::npos);
}

TEST(RobustFit, CauchyAtTheDefaultScaleMatchesTheCleanL2Fit) {
  const FitResult result = default_robust_fit(Loss::kCauchy);
  EXPECT_LT(good_readings_rms(result), 1.10 * clean_l2_rms());
  expect_flags_exactly_the_corrupted(result);
  EXPECT_TRUE(result.loss_scale_auto);
  EXPECT_NEAR(result.loss_scale_nT, 2.666 * kDefaultsNoise_nT, 0.3 * 2.666 * kDefaultsNoise_nT);
  // And it says how it ended in words: converged, or the best point found; never FAILURE.
  EXPECT_EQ(result.summary.end_state.find("FAILURE"), std::string::npos);
  EXPECT_TRUE(result.summary.end_state.rfind("converged", 0) == 0 ||
              result.summary.end_state.rfind("stopped at the best point found", 0) == 0)
      << result.summary.end_state;
}

TEST(RobustFit, HuberAtTheOldFixedScaleOf100IsPulledByTheOutliers) {
  // The contrast: the issue as reported, and that a fixed scale is still used as given.
  FitOptions options;
  options.loss = Loss::kHuber;
  options.loss_scale_nT = 100;
  const FitResult result = fit(defaults_corrupted_readings(), options);
  EXPECT_FALSE(result.loss_scale_auto);
  EXPECT_EQ(result.loss_scale_nT, 100);
  expect_flags_exactly_the_corrupted(result);
  EXPECT_GT(good_readings_rms(result), 1.3 * clean_l2_rms());
}

TEST(RobustFit, TheAutomaticScaleIsTheTuningConstantTimesTheNoise) {
  // Many clean readings: sigma is the simulated 10 nT to a few percent, and a = k sigma with the
  // 95 %-efficiency constants for a 3-vector residual (affine) and a scalar one (scalar).
  Simulation vector_sim;
  Simulation scalar_sim;
  scalar_sim.vector_reference = false;
  struct Case {
    Model model;
    Loss loss;
    double k;
    const Simulation* sim;
  };
  for (const Case& c : {Case{Model::kAffine, Loss::kHuber, 1.628, &vector_sim},
                        Case{Model::kAffine, Loss::kCauchy, 2.666, &vector_sim},
                        Case{Model::kScalar, Loss::kHuber, 1.345, &scalar_sim},
                        Case{Model::kScalar, Loss::kCauchy, 2.385, &scalar_sim}}) {
    FitOptions options;
    options.model = c.model;
    options.loss = c.loss;
    options.cross_validate = false;
    const FitResult result = fit(testing::simulate(*c.sim, 1000, 0, 51), options);
    EXPECT_TRUE(result.loss_scale_auto);
    EXPECT_NEAR(result.loss_scale_nT, c.k * c.sim->noise_nT, 0.06 * c.k * c.sim->noise_nT)
        << to_string(c.model) << " " << to_string(c.loss);
  }
}

TEST(RobustFit, TheAutomaticScaleOfAPerfectFitIsFloored) {
  // Noise-free: the residuals are round-off, and a would be ~0. The floor is 1e-6 of the mean
  // |F| per axis, times the loss's constant.
  Simulation sim;
  sim.noise_nT = 0;
  FitOptions options;
  options.loss = Loss::kHuber;
  const FitResult result = fit(testing::simulate(sim, 30, 0, 52), options);
  EXPECT_NEAR(result.loss_scale_nT, 1.628 * 1e-6 * testing::kSiteField_nT.norm(), 1e-9);
  EXPECT_TRUE(result.summary.converged) << result.summary.end_state;
  EXPECT_LT(result.fit_set.after.max_abs, 1e-6);
}

TEST(RobustFit, L2RecordsNoLossScale) {
  const FitResult result = fit(defaults_clean_readings(), FitOptions{});
  EXPECT_EQ(result.loss_scale_nT, 0);
  EXPECT_FALSE(result.loss_scale_auto);
}

}  // namespace
}  // namespace rig::solver
