// The Allan deviation of samples at rest, against the closed forms of white noise and of a
// random walk (issue 27: rig probe --noise measures the profile's noise model with it).
#include "rig/solver/allan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace rig::solver {
namespace {

std::vector<double> white(int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(50000.0 + normal(rng));
  return out;
}

TEST(Allan, WhiteNoiseFallsAsOneOverTheRootOfTheSamples) {
  const std::vector<double> s = white(20000, 1.5, 27);
  const std::vector<AllanPoint> curve = allan_deviation(s);
  ASSERT_GE(curve.size(), 10u);
  for (const AllanPoint& p : curve) {
    if (p.samples > 64) break;  // few independent differences beyond: a wide estimate
    EXPECT_NEAR(p.deviation * std::sqrt(p.samples) / 1.5, 1.0, 0.15) << p.samples;
  }
  const AxisNoise noise = axis_noise(curve);
  EXPECT_NEAR(noise.white, 1.5, 0.05);
}

// White noise plus a random walk: sigma^2 / m + K^2 m / 3 in the Allan variance, with its
// minimum at m = sqrt(3) sigma / K; there the floor is found.
TEST(Allan, ARandomWalkMakesAFloorWhereAveragingStopsHelping) {
  std::vector<double> s = white(40000, 1.5, 28);
  std::mt19937 rng(29);
  std::normal_distribution<double> step(0.0, 0.01);
  double walk = 0;
  for (double& x : s) x += (walk += step(rng));
  const AxisNoise noise = axis_noise(allan_deviation(s));
  ASSERT_GT(noise.floor_samples, 0);
  // sqrt(3) * 1.5 / 0.01 = 260 samples; the curve is sampled at powers of two.
  EXPECT_GE(noise.floor_samples, 64);
  EXPECT_LE(noise.floor_samples, 1024);
  const double expected = std::sqrt(2.0 * 1.5 * 0.01 / std::sqrt(3.0));  // at the minimum
  EXPECT_NEAR(noise.floor / expected, 1.0, 0.35);
  EXPECT_FALSE(axis_noise(allan_deviation(white(20000, 1.5, 30))).floor_samples > 0 &&
               axis_noise(allan_deviation(white(20000, 1.5, 30))).floor > 0.2);
}

TEST(Allan, FewerThanThreeSamplesHaveNoCurve) {
  EXPECT_TRUE(allan_deviation(std::vector<double>{1.0, 2.0}).empty());
  EXPECT_EQ(axis_noise({}).white, 0.0);
}

}  // namespace
}  // namespace rig::solver
