// Private to ordering*.cpp: the move-time cost between path nodes and the two solvers.
// Node 0 is the phase's start; attitude i is node i + 1. A path is the node sequence
// 0, p1, ..., pn with a free end (no cost past the last node).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rig/procedures/motion.h"

namespace rig::procedures::internal {

using Path = std::vector<std::size_t>;

// An improvement must beat this many seconds, so that rounding cannot make a search loop.
inline constexpr double kGainEpsilon_s = 1e-9;

// Move times between nodes. Small sets keep the whole matrix (n^2 doubles); large ones
// compute each time on demand, so that memory stays O(n) at 10 000 attitudes.
class MoveCost {
 public:
  MoveCost(const std::vector<drivers::Attitude>& attitudes, const drivers::Attitude& start,
           const AxisLimitsSet& limits);
  std::size_t nodes() const { return nodes_.size(); }
  double operator()(std::size_t i, std::size_t j) const {
    return matrix_.empty() ? move_time_s(nodes_[i], nodes_[j], limits_) : matrix_[i * size_ + j];
  }

 private:
  std::vector<drivers::Attitude> nodes_;
  AxisLimitsSet limits_;
  std::size_t size_;
  std::vector<double> matrix_;
};

double path_cost(const Path& path, const MoveCost& cost);

// The optimal path (Held-Karp); only for small sets (memory 2^n n).
Path exact_path(const MoveCost& cost);

// Local search from `initial`; at most `max_evaluations` candidate moves are evaluated.
Path improve_path(Path initial, const MoveCost& cost,
                  const std::vector<std::vector<std::size_t>>& neighbours,
                  std::int64_t max_evaluations);

// The `k` nearest attitude nodes (1..n) of every node 0..n, nearest first.
std::vector<std::vector<std::size_t>> nearest_neighbours(const MoveCost& cost, std::size_t k);

// Greedy: from the start, always to the nearest attitude not yet visited.
Path nearest_neighbour_path(const MoveCost& cost,
                            const std::vector<std::vector<std::size_t>>& neighbours);

}  // namespace rig::procedures::internal
