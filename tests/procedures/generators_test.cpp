// Generators: the paper's attitudes, grids, the sphere cover (coverage, limits), the solver of
// directions, the seeded holdout.
#include "rig/procedures/generators.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "procedure_test_util.h"

namespace rig::procedures {
namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}

// The largest angle from any direction of the sphere to the nearest of `points`, over a fine
// Fibonacci probe set: the covering radius, up to the probes' own spacing (~1.3 deg).
double covering_radius_deg(const std::vector<Eigen::Vector3d>& points) {
  double worst = 0;
  for (const Eigen::Vector3d& probe : fibonacci_directions(20000)) {
    double nearest = 180;
    for (const Eigen::Vector3d& p : points) nearest = std::min(nearest, angle_deg(probe, p));
    worst = std::max(worst, nearest);
  }
  return worst;
}

const Eigen::Vector3d kField = LabField{}.direction();

TEST(PaperAttitudes, AreTheTablesOfThePaper) {
  const auto a = paper_attitudes(3);
  ASSERT_EQ(a.size(), 13u);
  EXPECT_EQ(a[4].label, "t5");
  EXPECT_EQ(a[4].attitude.phi_deg, 180);
  EXPECT_EQ(a[4].attitude.gamma_deg, 16);
  EXPECT_EQ(a[4].attitude.theta_deg, -12);
  EXPECT_EQ(a[10].label, "v3");
  EXPECT_EQ(a[10].attitude.phi_deg, 144);
  EXPECT_EQ(a[10].attitude.gamma_deg, 40);
  EXPECT_EQ(a[10].attitude.theta_deg, -24);
  EXPECT_EQ(a[10].set, solver::ReadingSet::kTest);
  EXPECT_EQ(a[10].line, 3);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(a[static_cast<std::size_t>(k)].set, solver::ReadingSet::kFit);
}

TEST(GridAttitudes, CoverEveryCombinationWithPaddedLabels) {
  const auto a = grid_attitudes({AxisRange{0, 315, 45}, AxisRange{-20, 20, 20}, AxisRange{5, 5, 1}},
                                "g", solver::ReadingSet::kFit, 1);
  ASSERT_EQ(a.size(), 24u);
  EXPECT_EQ(a[0].label, "g01");
  EXPECT_EQ(a[23].label, "g24");
  EXPECT_EQ(a[23].attitude.phi_deg, 315);
  EXPECT_EQ(a[23].attitude.gamma_deg, 20);
  EXPECT_EQ(a[23].attitude.theta_deg, 5);
  EXPECT_EQ(AxisRange({0, 1, 0.1}).values().size(), 11u);
}

TEST(FibonacciDirections, AreUnitAndCoverTheSphere) {
  const auto d = fibonacci_directions(24);
  ASSERT_EQ(d.size(), 24u);
  for (const auto& v : d) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  // A cap of 4 pi / 24 steradians has a radius of 23.6 deg; the lattice's holes are wider.
  EXPECT_LT(covering_radius_deg(d), 35.0);
}

TEST(SolveDirection, ReachesADirectionSeenAtAKnownAttitude) {
  const auto& profile = testing::default_profile();
  const drivers::Attitude known{200, 35, -50};
  const Eigen::Vector3d target =
      drivers::attitude_rotation(profile.kinematics, known).transpose() * kField;
  const DirectionSolution s = solve_direction(target, kField, profile);
  EXPECT_LT(s.error_deg, 0.02);
  EXPECT_LT(angle_deg(s.reached, target), 0.02);
}

// The covering radius over the part of the sphere `profile` can reach: probes it cannot
// reach (the cap around the field's antipode, for the default rig) do not count.
double reachable_covering_radius_deg(const std::vector<Eigen::Vector3d>& points,
                                     const drivers::RigProfile& profile, double* reachable_share) {
  const DirectionSolver solver(kField, profile);
  double worst = 0;
  int reachable = 0;
  const auto probes = fibonacci_directions(800);
  for (const Eigen::Vector3d& probe : probes) {
    if (solver.solve(probe).error_deg > kReachable_deg) continue;
    ++reachable;
    double nearest = 180;
    for (const Eigen::Vector3d& p : points) nearest = std::min(nearest, angle_deg(probe, p));
    worst = std::max(worst, nearest);
  }
  *reachable_share = static_cast<double>(reachable) / static_cast<double>(probes.size());
  return worst;
}

void expect_inside_limits(const SphereCover& cover, const drivers::RigProfile& profile) {
  for (std::size_t k = 0; k < cover.attitudes.size(); ++k) {
    const PlannedAttitude& a = cover.attitudes[k];
    for (std::size_t axis = 0; axis < 3; ++axis)
      EXPECT_TRUE(profile.turntable.limits[axis].allows(a.attitude[axis])) << a.label;
    const Eigen::Vector3d seen =
        drivers::attitude_rotation(profile.kinematics, a.attitude).transpose() * kField;
    EXPECT_LT(angle_deg(seen, cover.directions[k]), 1e-9) << a.label;
  }
}

TEST(SphereCover, TwentyFourDirectionsCoverWhatTheDefaultRigReaches) {
  const auto& profile = testing::default_profile();
  SphereGenerator generator;
  generator.count = 24;
  const SphereCover cover = sphere_cover(generator, kField, profile);
  ASSERT_EQ(cover.attitudes.size(), 24u);
  EXPECT_EQ(cover.attitudes.front().label, "s01");
  EXPECT_LE(cover.worst_error_deg, kReachable_deg);
  expect_inside_limits(cover, profile);
  // +-90 degrees of tilt on two axes cannot turn a field dipping 60 degrees fully upside down.
  double share = 0;
  const double radius = reachable_covering_radius_deg(cover.directions, profile, &share);
  EXPECT_GT(share, 0.6);
  EXPECT_LT(share, 1.0);
  EXPECT_NEAR(cover.reachable_fraction, share, 0.1);
  // A cap of 4 pi share / 24 steradians has a radius of about 22 degrees.
  EXPECT_LT(radius, 35.0);
}

TEST(SphereCover, StaysInsideNarrowLimitsAndCoversTheBandTheyReach) {
  drivers::RigProfile narrow = testing::default_profile();
  for (std::size_t axis = 1; axis < 3; ++axis) {
    narrow.turntable.limits[axis].min_deg = -20;
    narrow.turntable.limits[axis].max_deg = 20;
  }
  SphereGenerator generator;
  generator.count = 12;
  const SphereCover cover = sphere_cover(generator, kField, narrow);
  ASSERT_EQ(cover.attitudes.size(), 12u);
  expect_inside_limits(cover, narrow);
  for (const auto& a : cover.attitudes)
    for (std::size_t axis = 1; axis < 3; ++axis)
      EXPECT_LE(std::abs(a.attitude[axis]), 20.0) << a.label;
  EXPECT_LE(cover.worst_error_deg, kReachable_deg);
  EXPECT_LT(cover.reachable_fraction, 0.5);
}

TEST(RandomHoldout, IsDeterministicBySeedAndMovesOnlyFitAttitudes) {
  const auto base = grid_attitudes({AxisRange{0, 350, 10}, AxisRange{}, AxisRange{}}, "g",
                                   solver::ReadingSet::kFit, 1);
  auto test_labels = [&](std::uint64_t seed) {
    auto a = base;
    a[0].set = solver::ReadingSet::kTest;
    apply_random_holdout(a, 5, seed);
    std::vector<std::string> out;
    for (const auto& x : a)
      if (x.set == solver::ReadingSet::kTest) out.push_back(x.label);
    return out;
  };
  const auto first = test_labels(42);
  EXPECT_EQ(first.size(), 6u);  // the one written as test, and 5 more
  EXPECT_EQ(first.front(), "g01");
  EXPECT_EQ(test_labels(42), first);
  EXPECT_NE(test_labels(43), first);
  auto too_many = base;
  EXPECT_THROW(apply_random_holdout(too_many, 37, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rig::procedures
