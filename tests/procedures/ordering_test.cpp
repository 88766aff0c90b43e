// shortest-time ordering: a permutation, never slower than as written, much faster on sphere24.
#include "rig/procedures/ordering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "procedure_test_util.h"
#include "rig/procedures/plan.h"

namespace rig::procedures {
namespace {

const AxisLimitsSet& limits() { return testing::default_profile().turntable.limits; }

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  return order;
}

TEST(ShortestTimeOrder, FindsTheObviousOrderOnALine) {
  const std::vector<drivers::Attitude> attitudes{{0, 30, 0}, {0, 10, 0}, {0, 50, 0}, {0, 20, 0}};
  const auto order = shortest_time_order(attitudes, {0, 0, 0}, limits());
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 3, 0, 2}));
}

TEST(ShortestTimeOrder, UsesTheWayRoundOfAContinuousAxis) {
  // From heading 0: 350, 340 (back over 0) then 20 takes 2 t(10) + t(40) = 3.466 s, less than
  // 20, 350, 340: t(20) + t(30) + t(10) = 3.483 s (t(10) is a triangle, the rest trapezoids).
  const std::vector<drivers::Attitude> attitudes{{340, 0, 0}, {20, 0, 0}, {350, 0, 0}};
  const auto order = shortest_time_order(attitudes, {0, 0, 0}, limits());
  EXPECT_EQ(order, (std::vector<std::size_t>{2, 0, 1}));
  const double t10 = 2 * std::sqrt(10.0 / 60), t40 = 40.0 / 30 + 0.5;
  EXPECT_NEAR(path_move_time_s(attitudes, order, {0, 0, 0}, limits()), 2 * t10 + t40, 1e-12);
}

TEST(ShortestTimeOrder, MatchesTheExhaustiveOptimumOnSmallSets) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> heading(0, 360), tilt(-90, 90);
  int optimal = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<drivers::Attitude> attitudes;
    for (int k = 0; k < 6; ++k) attitudes.push_back({heading(random), tilt(random), tilt(random)});
    auto order = identity(attitudes.size());
    double best = path_move_time_s(attitudes, order, {0, 0, 0}, limits());
    while (std::next_permutation(order.begin(), order.end()))
      best = std::min(best, path_move_time_s(attitudes, order, {0, 0, 0}, limits()));
    const double found = path_move_time_s(
        attitudes, shortest_time_order(attitudes, {0, 0, 0}, limits()), {0, 0, 0}, limits());
    EXPECT_LE(found, best * 1.05) << "trial " << trial;  // a local search: near, not always at
    optimal += found <= best + 1e-9;
  }
  EXPECT_GE(optimal, 15);
}

std::vector<drivers::Attitude> random_attitudes(std::mt19937& random, std::size_t n) {
  std::uniform_real_distribution<double> heading(0, 360), tilt(-90, 90);
  std::vector<drivers::Attitude> attitudes;
  for (std::size_t k = 0; k < n; ++k)
    attitudes.push_back({heading(random), tilt(random), tilt(random)});
  return attitudes;
}

double brute_force_optimum(const std::vector<drivers::Attitude>& attitudes) {
  auto order = identity(attitudes.size());
  double best = path_move_time_s(attitudes, order, {0, 0, 0}, limits());
  while (std::next_permutation(order.begin(), order.end()))
    best = std::min(best, path_move_time_s(attitudes, order, {0, 0, 0}, limits()));
  return best;
}

TEST(ShortestTimeOrder, IsExactlyOptimalUpToTheExactBound) {
  std::mt19937 random(11);
  for (int trial = 0; trial < 10; ++trial) {
    const auto attitudes = random_attitudes(random, 8);
    const double found = path_move_time_s(
        attitudes, shortest_time_order(attitudes, {0, 0, 0}, limits()), {0, 0, 0}, limits());
    EXPECT_NEAR(found, brute_force_optimum(attitudes), 1e-9) << "trial " << trial;
  }
}

// The local search measured against the exact optimum at the largest exact size.
TEST(ShortestTimeOrder, LocalSearchEndsWithinAFewPercentOfTheOptimum) {
  std::mt19937 random(12);
  double worst_gap = 0, sum_gap = 0;
  constexpr int kTrials = 20;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto attitudes = random_attitudes(random, kExactOrderingMax);
    const auto exact = shortest_time_order(attitudes, {0, 0, 0}, limits());
    const auto local =
        shortest_time_order(attitudes, {0, 0, 0}, limits(), OrderingMethod::kLocalSearch);
    const double optimum = path_move_time_s(attitudes, exact, {0, 0, 0}, limits());
    const double gap = path_move_time_s(attitudes, local, {0, 0, 0}, limits()) / optimum - 1;
    ASSERT_GE(gap, -1e-12) << "the local search beat the exact optimum, trial " << trial;
    EXPECT_LE(path_lower_bound_s(attitudes, {0, 0, 0}, limits()), optimum + 1e-9);
    worst_gap = std::max(worst_gap, gap);
    sum_gap += gap;
  }
  EXPECT_LE(sum_gap / kTrials, 0.03);
  EXPECT_LE(worst_gap, 0.12);
}

// Thousands of attitudes: the matrix-free path (above 2 000 nodes) and the evaluation budget.
TEST(ShortestTimeOrder, OrdersThousandsOfAttitudesWithoutTheFullMatrix) {
  std::mt19937 random(13);
  const auto attitudes = random_attitudes(random, 2500);
  const drivers::Attitude start{0, 0, 0};
  const auto order = shortest_time_order(attitudes, start, limits());
  auto sorted = order;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted, identity(attitudes.size()));
  const double found = path_move_time_s(attitudes, order, start, limits());
  const double written = path_move_time_s(attitudes, identity(attitudes.size()), start, limits());
  const double bound = path_lower_bound_s(attitudes, start, limits());
  EXPECT_LT(found, 0.25 * written);  // random order wanders; a good path is much shorter
  EXPECT_GE(found, bound);
  EXPECT_LE(found, 1.6 * bound) << "found " << found << " s, lower bound " << bound << " s";
}

TEST(ShortestTimeOrder, NeverSlowerThanAsWrittenOnRandomSets) {
  std::mt19937 random(20121);  // fixed seed: the same sets on every run
  std::uniform_real_distribution<double> heading(0, 360), tilt(-90, 90);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 30);
    std::vector<drivers::Attitude> attitudes;
    for (std::size_t k = 0; k < n; ++k)
      attitudes.push_back({heading(random), tilt(random), tilt(random)});
    const drivers::Attitude start{heading(random), tilt(random), tilt(random)};
    const auto order = shortest_time_order(attitudes, start, limits());
    auto sorted = order;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, identity(n)) << "not a permutation, trial " << trial;
    EXPECT_LE(path_move_time_s(attitudes, order, start, limits()),
              path_move_time_s(attitudes, identity(n), start, limits()) + 1e-9)
        << "trial " << trial;
  }
}

TEST(ShortestTimeOrder, IsDeterministic) {
  const Plan a = plan(testing::example("sphere24.toml"), testing::default_profile());
  const Plan b = plan(testing::example("sphere24.toml"), testing::default_profile());
  ASSERT_EQ(a.phases.size(), b.phases.size());
  for (std::size_t p = 0; p < a.phases.size(); ++p)
    for (std::size_t k = 0; k < a.phases[p].steps.size(); ++k)
      EXPECT_EQ(a.phases[p].steps[k].target.label, b.phases[p].steps[k].target.label);
}

TEST(ShortestTimeOrder, IsAtLeastTwentyPercentFasterOnTheSphere24Example) {
  const Plan p = plan(testing::example("sphere24.toml"), testing::default_profile());
  ASSERT_EQ(p.phases.size(), 2u);
  for (const PhasePlan& phase : p.phases) {
    ASSERT_EQ(phase.steps.size(), 24u);
    EXPECT_LE(phase.total.move_s, 0.8 * phase.as_written_move_s)
        << phase.phase.name << ": " << phase.total.move_s << " s against "
        << phase.as_written_move_s << " s as written";
  }
}

}  // namespace
}  // namespace rig::procedures
