// Ordering a phase's attitudes (`ordering = "shortest-time"`): an open path from the phase's
// start position through every attitude, minimising the total move time of motion.h.
//
// The move time is a metric-like symmetric cost, so this is an open travelling-salesman path
// with a fixed start. Construction: nearest neighbour from the start, and the written order;
// improvement of each: 2-opt (reverse a stretch of the path) and or-opt (move a run of 1..3
// attitudes elsewhere, either way round) until no move shortens the path (Lin 1965, Or 1976).
// The better result is kept; it is never longer than the written order, since improvement
// starts from it too. Deterministic: no randomness, first-improvement in index order.
#pragma once

#include <cstddef>
#include <vector>

#include "rig/procedures/motion.h"

namespace rig::procedures {

// Total move time of visiting `attitudes` in `order` (indices) starting at `start`.
double path_move_time_s(const std::vector<drivers::Attitude>& attitudes,
                        const std::vector<std::size_t>& order, const drivers::Attitude& start,
                        const AxisLimitsSet& limits);

// A visiting order (a permutation of 0..n-1) of short total move time.
std::vector<std::size_t> shortest_time_order(const std::vector<drivers::Attitude>& attitudes,
                                             const drivers::Attitude& start,
                                             const AxisLimitsSet& limits);

}  // namespace rig::procedures
