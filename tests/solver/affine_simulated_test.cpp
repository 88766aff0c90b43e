// The affine model on simulated data with known truth (simulation.h, fixed seeds).
#include <gtest/gtest.h>

#include <string>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::parameter;
using testing::simulate;
using testing::Simulation;

TEST(AffineFit, RecoversSimulatedParametersWithinFourStandardErrors) {
  const Simulation sim;
  const FitResult result = fit(simulate(sim, 200, 0, 11), FitOptions{});
  ASSERT_EQ(result.parameters.size(), 12u);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      const Parameter& p = parameter(result, "A" + std::to_string(j + 1) + std::to_string(k + 1));
      EXPECT_GT(p.std_error, 0) << p.name;
      EXPECT_NEAR(p.value, sim.truth.A(j, k), 4 * p.std_error) << p.name;
    }
    const Parameter& p = parameter(result, "b" + std::to_string(j + 1));
    EXPECT_GT(p.std_error, 0) << p.name;
    EXPECT_NEAR(p.value, sim.truth.b(j), 4 * p.std_error) << p.name;
  }
  EXPECT_TRUE(result.warnings.empty());
  EXPECT_LT(result.condition_number, 1e3);
}

TEST(AffineFit, StandardErrorsMatchTheScatterOfRepeatedFits) {
  // The reported standard error of b1 against its spread over independent noise draws.
  const Simulation sim;
  FitOptions options;
  options.cross_validate = false;
  double sum = 0, sum_squares = 0, reported = 0;
  const int kRuns = 40;
  for (int run = 0; run < kRuns; ++run) {
    const FitResult result = fit(simulate(sim, 60, 0, 100 + run), options);
    const double b1 = parameter(result, "b1").value;
    sum += b1;
    sum_squares += b1 * b1;
    reported += parameter(result, "b1").std_error / kRuns;
  }
  const double mean = sum / kRuns;
  const double spread = std::sqrt((sum_squares - kRuns * mean * mean) / (kRuns - 1));
  // The sample SD of 40 draws is within ~22% (2 SD) of the true one; allow 35%.
  EXPECT_NEAR(spread / reported, 1.0, 0.35);
}

TEST(AffineFit, HeldOutErrorsApproachTheNoiseFloor) {
  // Bound: with Fm = A F + b + e, F^ - F = A^-1 e + (parameter error), and |F^| - |F| is
  // its projection on F's direction: variance sigma^2 |A^-T u|^2 (within 5% of sigma^2 for
  // this A) plus ~4 sigma^2 / n_fit from the parameters. So the held-out RMS is sigma
  // within ~5%, and its sampling spread on 200 readings is 1/sqrt(400) = 5%: the bounds
  // [0.8, 1.25] sigma are 4 standard deviations wide.
  const Simulation sim;
  const FitResult result = fit(simulate(sim, 200, 200, 12), FitOptions{});
  ASSERT_TRUE(result.test_set.has_value());
  EXPECT_EQ(result.test_set->after.n, 200);
  EXPECT_GT(result.test_set->after.rms, 0.8 * sim.noise_nT);
  EXPECT_LT(result.test_set->after.rms, 1.25 * sim.noise_nT);
  // Before compensation the errors are those of the carrier: hundreds of nT or more.
  EXPECT_GT(result.test_set->before.rms, 300.0);
  for (const ReadingResult& r : result.readings) {
    ASSERT_TRUE(r.vector_residual_nT.has_value());
    EXPECT_LT(r.vector_residual_nT->norm(), 6 * sim.noise_nT) << r.label;
  }
}

TEST(AffineFit, LeaveOneOutEqualsAGenuineRefit) {
  const Simulation sim;
  const std::vector<ReadingPair> readings = simulate(sim, 20, 0, 13);
  const FitResult result = fit(readings, FitOptions{});
  ASSERT_EQ(result.cross_validation_method, "leave-one-out");
  FitOptions no_cv;
  no_cv.cross_validate = false;
  for (std::size_t left_out : {0u, 7u, 19u}) {
    std::vector<ReadingPair> reduced = readings;
    reduced.erase(reduced.begin() + static_cast<std::ptrdiff_t>(left_out));
    const FitResult refit = fit(reduced, no_cv);
    const ReadingPair& r = readings[left_out];
    const double expected = correct(refit.M, refit.b, r.measured_nT).norm() - r.reference_total_nT;
    ASSERT_TRUE(result.readings[left_out].cv_after_nT.has_value());
    EXPECT_NEAR(*result.readings[left_out].cv_after_nT, expected, 1e-6);
  }
}

TEST(AffineFit, UsesKFoldAboveTheLeaveOneOutLimit) {
  FitOptions options;
  options.leave_one_out_max = 100;
  const FitResult result = fit(simulate(Simulation{}, 150, 0, 14), options);
  EXPECT_EQ(result.cross_validation_method, "10-fold");
  ASSERT_TRUE(result.cross_validation.has_value());
  EXPECT_EQ(result.cross_validation->after.n, 150);
  // Held-out-by-fold errors are close to the noise floor too.
  EXPECT_LT(result.cross_validation->after.rms, 1.3 * Simulation{}.noise_nT);
}

TEST(AffineFit, SummaryDescribesTheSolver) {
  const FitResult result = fit(simulate(Simulation{}, 50, 0, 15), FitOptions{});
  EXPECT_NE(result.summary.algorithm.find("LD_LBFGS"), std::string::npos);
  EXPECT_FALSE(result.summary.termination.empty());
  EXPECT_GT(result.summary.iterations, 0);
  EXPECT_LE(result.summary.final_cost, result.summary.initial_cost * (1 + 1e-12));
  EXPECT_GT(result.summary.seconds, 0);
  EXPECT_TRUE(result.outliers.empty());
}

}  // namespace
}  // namespace rig::solver
