// Ordering a phase's attitudes (`ordering = "shortest-time"`): an open path from the phase's
// start position through every attitude, minimising the total move time of motion.h.
//
// The move time is a symmetric cost, so this is an open travelling-salesman path with a fixed
// start, solved in bounded time and memory whatever the size (a procedure may list 10 000
// attitudes):
// - up to kExactOrderingMax attitudes, exactly, by Held-Karp dynamic programming over subsets
//   (Held & Karp 1962): O(2^n n^2), a few milliseconds at the bound;
// - above that, by local search: nearest neighbour from the start, and the written order, each
//   improved by 2-opt (reverse a stretch) and or-opt (move a run of 1..3 attitudes elsewhere,
//   either way round) restricted to each attitude's nearest neighbours, with don't-look bits
//   (Johnson & McGeoch 1997, "The TSP: a case study in local optimization"). The search stops at
//   a local optimum or after a fixed number of move evaluations, whichever comes first, so its
//   time is bounded by a count, not a clock: the same input always gives the same order.
// The better result is kept; it is never longer than the written order, since improvement
// starts from it too. docs/benchmarks.md says how far from optimal it ends.
#pragma once

#include <cstddef>
#include <vector>

#include "rig/procedures/motion.h"

namespace rig::procedures {

inline constexpr std::size_t kExactOrderingMax = 12;

enum class OrderingMethod {
  kAuto,         // exact up to kExactOrderingMax attitudes, local search above
  kLocalSearch,  // local search at any size (for measuring it against the exact optimum)
};

// Total move time of visiting `attitudes` in `order` (indices) starting at `start`.
double path_move_time_s(const std::vector<drivers::Attitude>& attitudes,
                        const std::vector<std::size_t>& order, const drivers::Attitude& start,
                        const AxisLimitsSet& limits);

// A visiting order (a permutation of 0..n-1) of short total move time.
std::vector<std::size_t> shortest_time_order(const std::vector<drivers::Attitude>& attitudes,
                                             const drivers::Attitude& start,
                                             const AxisLimitsSet& limits,
                                             OrderingMethod method = OrderingMethod::kAuto);

// A lower bound on the shortest open path from `start` through every attitude: the weight of a
// minimum spanning tree (any such path is a spanning tree). O(n^2) time, O(n) memory; for
// saying how far an order is from optimal.
double path_lower_bound_s(const std::vector<drivers::Attitude>& attitudes,
                          const drivers::Attitude& start, const AxisLimitsSet& limits);

}  // namespace rig::procedures
