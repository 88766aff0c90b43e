// Robust losses: two of 30 readings corrupted by 2500 nT on one axis.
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

}  // namespace
}  // namespace rig::solver
