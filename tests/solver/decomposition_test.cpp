// The paper's decomposition (eq. 15) and the correction of later readings.
#include <gtest/gtest.h>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

// Hand-made: K = diag(1.1, 0.9, 1.2), C with one 0.02 cross term, Fc = (100, -200, 50) nT.
// By hand: A = K C = [[1.1, 0.022, 0], [0, 0.9, 0], [0, 0, 1.2]] and
// b = (K + I) Fc = (2.1 * 100, 1.9 * -200, 2.2 * 50) = (210, -380, 110) nT.
const Mat3 kC{{1, 0.02, 0}, {0, 1, 0}, {0, 0, 1}};
const Mat3 kA{{1.1, 0.022, 0}, {0, 0.9, 0}, {0, 0, 1.2}};
const Vec3 kB{210, -380, 110};

std::vector<ReadingPair> noise_free(int n) {
  testing::Simulation sim;
  sim.truth = {kA, kB};
  sim.noise_nT = 0;
  return testing::simulate(sim, n, 0, 51);
}

TEST(Decomposition, SplitsAIntoKAndFcWithAGivenC) {
  FitOptions options;
  options.orthogonality = kC;
  const FitResult result = fit(noise_free(12), options);
  ASSERT_TRUE(result.decomposition.has_value());
  const Decomposition& d = *result.decomposition;
  EXPECT_TRUE(d.orthogonality_given);
  EXPECT_TRUE(d.C.isApprox(kC));
  EXPECT_TRUE(d.K.isApprox(Mat3(Vec3(1.1, 0.9, 1.2).asDiagonal()), 1e-9)) << d.K;
  EXPECT_NEAR(d.Fc.x(), 100, 1e-5);
  EXPECT_NEAR(d.Fc.y(), -200, 1e-5);
  EXPECT_NEAR(d.Fc.z(), 50, 1e-5);
}

TEST(Decomposition, UsesTheIdentityWhenCIsUnknown) {
  const FitResult result = fit(noise_free(12), FitOptions{});
  ASSERT_TRUE(result.decomposition.has_value());
  EXPECT_FALSE(result.decomposition->orthogonality_given);
  EXPECT_TRUE(result.decomposition->K.isApprox(kA, 1e-9));
  // Fc = (A + I)^-1 b; by hand, with A + I = [[2.1, 0.022, 0], [0, 1.9, 0], [0, 0, 2.2]]:
  // Fc_y = -380 / 1.9 = -200, Fc_z = 110 / 2.2 = 50, Fc_x = (210 - 0.022 * -200) / 2.1.
  EXPECT_NEAR(result.decomposition->Fc.x(), (210 + 4.4) / 2.1, 1e-5);
  EXPECT_NEAR(result.decomposition->Fc.y(), -200, 1e-5);
  EXPECT_NEAR(result.decomposition->Fc.z(), 50, 1e-5);
}

TEST(Correct, RoundTripsAReadingGeneratedByTheModel) {
  const Vec3 F{12000, -30000, 35000};
  const Vec3 Fm = kA * F + kB;
  // By hand, A^-1 = [[1/1.1, -0.022/(1.1*0.9), 0], [0, 1/0.9, 0], [0, 0, 1/1.2]].
  const Mat3 M{{1 / 1.1, -0.022 / (1.1 * 0.9), 0}, {0, 1 / 0.9, 0}, {0, 0, 1 / 1.2}};
  EXPECT_TRUE(correct(M, kB, Fm).isApprox(F, 1e-12));
  // And with the fitted correction.
  const FitResult result = fit(noise_free(12), FitOptions{});
  EXPECT_TRUE(correct(result.M, result.b, Fm).isApprox(F, 1e-9));
  EXPECT_TRUE(result.M.isApprox(M, 1e-9));
}

}  // namespace
}  // namespace rig::solver
