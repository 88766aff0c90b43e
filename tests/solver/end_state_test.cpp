// How a fit says it ended (SolverSummary::end_state): converged, or the best point found, in
// words, never a bare NLopt code such as FAILURE for a fit that is used.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lbfgs.h"
#include "rig/solver/fit.h"
#include "simulation.h"
#include "sphere_simulation.h"

namespace rig::solver {
namespace {

using testing::Simulation;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// Converged or an honestly worded fallback, and no raw NLopt failure code in the words.
void expect_honest_end_state(const SolverSummary& summary) {
  EXPECT_FALSE(contains(summary.end_state, "FAILURE")) << summary.end_state;
  EXPECT_FALSE(contains(summary.end_state, "ROUNDOFF_LIMITED")) << summary.end_state;
  EXPECT_TRUE(starts_with(summary.end_state, "converged") ||
              starts_with(summary.end_state, "stopped at the best point found"))
      << summary.end_state;
  EXPECT_EQ(summary.converged, starts_with(summary.end_state, "converged")) << summary.end_state;
}

TEST(SolverEndState, AConvergedAffineFitSaysConverged) {
  const FitResult result = fit(testing::simulate(Simulation{}, 30, 0, 41), FitOptions{});
  EXPECT_TRUE(result.summary.converged);
  EXPECT_TRUE(starts_with(result.summary.end_state, "converged")) << result.summary.end_state;
  EXPECT_FALSE(result.summary.termination.empty());
}

TEST(SolverEndState, ScalarOnA24AttitudeSphereConverges) {
  // The sphere24 procedure's cover, 18 fit readings, noise 0.5 nT per axis (the simulator's
  // 1.5 nT averaged over 10 samples). With this seed LBFGS alone ended with NLopt FAILURE at the
  // minimum (its line search cannot resolve a decrease there), which used to be the fit's
  // reported state.
  Simulation sim;
  sim.noise_nT = 0.5;
  sim.vector_reference = false;
  FitOptions options;
  options.model = Model::kScalar;
  const FitResult result = fit(testing::simulate_sphere24(sim, 5), options);
  expect_honest_end_state(result.summary);
  EXPECT_TRUE(result.summary.converged) << result.summary.end_state;
  // And it is a good fit: 9 unknowns from 18 readings leave the fit RMS below the noise.
  EXPECT_LT(result.fit_set.after.rms, sim.noise_nT);
  ASSERT_TRUE(result.test_set.has_value());
  EXPECT_LT(result.test_set->after.rms, 3 * sim.noise_nT);
}

TEST(SolverEndState, CauchyAtAFixedScaleOnOutliersEndsHonestly) {
  // Two of 30 readings off by 2500 nT, Cauchy at 100 nT: LBFGS stalled with FAILURE here.
  Simulation sim;
  sim.noise_nT = 5;
  std::vector<ReadingPair> readings = testing::simulate(sim, 30, 0, 4);
  readings[7].measured_nT.x() += 2500;
  readings[19].measured_nT.z() -= 2500;
  FitOptions options;
  options.loss = Loss::kCauchy;
  options.loss_scale_nT = 100;
  const FitResult result = fit(readings, options);
  expect_honest_end_state(result.summary);
}

// The driver itself, on objectives whose end is known.

TEST(SolverEndState, AStallThatNoRetryResolvesFallsBackToTheStartPoint) {
  // The gradient handed over points uphill: no line search finds a decrease, and every point
  // but the start is worse. LBFGS stalls, the retry cannot converge either (within its own
  // allowance, well inside the caller's 1000); the start is the answer, and the words say so.
  const internal::Objective uphill = [](const double* u, double* gradient) {
    if (gradient) {
      gradient[0] = -2 * u[0] - 1;
      gradient[1] = -2 * u[1] - 1;
    }
    return u[0] * u[0] + u[1] * u[1];
  };
  const internal::LbfgsResult result = internal::minimise_lbfgs(2, uphill, 1000);
  EXPECT_FALSE(result.converged) << result.termination << ": " << result.end_state;
  EXPECT_TRUE(starts_with(result.end_state, "stopped at the best point found")) << result.end_state;
  EXPECT_TRUE(contains(result.end_state, "the fit is the start point")) << result.end_state;
  EXPECT_EQ(result.runs, 2);
  EXPECT_LT(result.evaluations, 1000);
  EXPECT_FALSE(contains(result.end_state, "FAILURE")) << result.end_state;
  EXPECT_EQ(result.u, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(result.value, 0.0);
}

TEST(SolverEndState, TheEvaluationLimitIsNotCalledConverged) {
  // Rosenbrock from (0, 0) (minimum at (1, 1)) with 5 evaluations: far from done.
  const internal::Objective rosenbrock = [](const double* u, double* gradient) {
    const double a = 1 - u[0];
    const double b = u[1] - u[0] * u[0];
    if (gradient) {
      gradient[0] = -2 * a - 400 * u[0] * b;
      gradient[1] = 200 * b;
    }
    return a * a + 100 * b * b;
  };
  const internal::LbfgsResult result = internal::minimise_lbfgs(2, rosenbrock, 5);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.termination, "MAXEVAL_REACHED");
  EXPECT_TRUE(starts_with(result.end_state, "stopped at the evaluation limit (5)"))
      << result.end_state;
  EXPECT_LE(result.evaluations, 5);
  EXPECT_LT(result.value, 1.0);  // the best point, better than the start's 1
}

TEST(SolverEndState, AQuadraticConvergesInOneRun) {
  const internal::Objective bowl = [](const double* u, double* gradient) {
    if (gradient) {
      gradient[0] = 2 * (u[0] - 3);
      gradient[1] = 8 * (u[1] + 1);
    }
    return (u[0] - 3) * (u[0] - 3) + 4 * (u[1] + 1) * (u[1] + 1);
  };
  const internal::LbfgsResult result = internal::minimise_lbfgs(2, bowl, 200);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_EQ(result.runs, 1);
  EXPECT_TRUE(starts_with(result.end_state, "converged")) << result.end_state;
  EXPECT_NEAR(result.u[0], 3, 1e-6);
  EXPECT_NEAR(result.u[1], -1, 1e-6);
}

}  // namespace
}  // namespace rig::solver
