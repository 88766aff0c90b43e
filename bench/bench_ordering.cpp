// shortest-time ordering (issue 10, item 9): time, and distance from optimal, by size.
//   build/bin/bench_ordering
// Attitudes are uniform random (heading 0..360, tilts -90..90, fixed seed) on the default
// profile's axis limits, from (0, 0, 0). Counters:
//   path_s      the ordered path's move time; written_s the written order's
//   bound_s     a lower bound on the optimum (minimum spanning tree; O(n^2), not timed)
//   gap_bound   path_s / bound_s - 1: an upper bound on the distance from optimal
//   gap_exact   (12 attitudes only) the local search's path against the exact optimum
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/ordering.h"

#ifndef RIG_DEFAULT_PROFILE
#error "RIG_DEFAULT_PROFILE must name drivers/profiles/default.toml"
#endif

namespace {

using namespace rig;

const procedures::AxisLimitsSet& limits() {
  static const auto profile = drivers::load_profile(RIG_DEFAULT_PROFILE);
  return profile.turntable.limits;
}

std::vector<drivers::Attitude> random_attitudes(std::size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> heading(0, 360), tilt(-90, 90);
  std::vector<drivers::Attitude> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back({heading(random), tilt(random), tilt(random)});
  return out;
}

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  return order;
}

void BM_ShortestTimeOrder(benchmark::State& state) {
  const auto attitudes = random_attitudes(static_cast<std::size_t>(state.range(0)), 2026);
  const drivers::Attitude start{0, 0, 0};
  std::vector<std::size_t> order;
  for (auto _ : state) {
    order = procedures::shortest_time_order(attitudes, start, limits());
    benchmark::DoNotOptimize(order.data());
  }
  const double path = procedures::path_move_time_s(attitudes, order, start, limits());
  const double bound = procedures::path_lower_bound_s(attitudes, start, limits());
  state.counters["path_s"] = path;
  state.counters["written_s"] =
      procedures::path_move_time_s(attitudes, identity(attitudes.size()), start, limits());
  state.counters["bound_s"] = bound;
  state.counters["gap_bound"] = path / bound - 1;
}
BENCHMARK(BM_ShortestTimeOrder)
    ->Arg(12)->Arg(24)->Arg(100)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond)->Iterations(1);

// The local search where the exact optimum is known: mean and worst gap over 50 random sets.
void BM_LocalSearchAgainstExact(benchmark::State& state) {
  const drivers::Attitude start{0, 0, 0};
  double sum = 0, worst = 0;
  int optimal = 0;
  constexpr int kSets = 50;
  for (auto _ : state) {
    sum = worst = 0;
    optimal = 0;
    for (int set = 0; set < kSets; ++set) {
      const auto attitudes =
          random_attitudes(procedures::kExactOrderingMax, static_cast<unsigned>(set));
      const double exact = procedures::path_move_time_s(
          attitudes, procedures::shortest_time_order(attitudes, start, limits()), start, limits());
      const double local = procedures::path_move_time_s(
          attitudes,
          procedures::shortest_time_order(attitudes, start, limits(),
                                          procedures::OrderingMethod::kLocalSearch),
          start, limits());
      const double gap = local / exact - 1;
      sum += gap;
      worst = std::max(worst, gap);
      optimal += gap < 1e-12;
    }
  }
  state.counters["gap_exact_mean"] = sum / kSets;
  state.counters["gap_exact_worst"] = worst;
  state.counters["optimal_of_50"] = optimal;
}
BENCHMARK(BM_LocalSearchAgainstExact)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
