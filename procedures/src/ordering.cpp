#include "rig/procedures/ordering.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace rig::procedures {

namespace {

// An improvement must beat this many seconds, so that rounding cannot make it loop.
constexpr double kGainEpsilon_s = 1e-9;
// Bound on improving moves applied, so that a very large grid still ends in reasonable time.
constexpr int kMaxImprovements = 20000;

// Node 0 is the start; attitude i is node i + 1. Symmetric: the time depends only on |travel|.
class CostMatrix {
 public:
  CostMatrix(const std::vector<drivers::Attitude>& attitudes, const drivers::Attitude& start,
             const AxisLimitsSet& limits)
      : n_(attitudes.size() + 1), cost_(n_ * n_, 0.0) {
    auto node = [&](std::size_t k) -> const drivers::Attitude& {
      return k == 0 ? start : attitudes[k - 1];
    };
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = i + 1; j < n_; ++j)
        cost_[i * n_ + j] = cost_[j * n_ + i] = move_time_s(node(i), node(j), limits);
  }
  double operator()(std::size_t i, std::size_t j) const { return cost_[i * n_ + j]; }

 private:
  std::size_t n_;
  std::vector<double> cost_;
};

// A path is the node sequence 0, p1, ..., pn; the end is free (cost 0 past the last node).
using Path = std::vector<std::size_t>;

double path_cost(const Path& path, const CostMatrix& c) {
  double total = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) total += c(path[k - 1], path[k]);
  return total;
}

Path nearest_neighbour(std::size_t n, const CostMatrix& c) {
  Path path{0};
  std::vector<bool> used(n + 1, false);
  used[0] = true;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t j = 1; j <= n; ++j) {
      if (!used[j] && c(path.back(), j) < best_cost - kGainEpsilon_s) {
        best = j;
        best_cost = c(path.back(), j);
      }
    }
    used[best] = true;
    path.push_back(best);
  }
  return path;
}

// 2-opt: reversing path[i..j] changes only the two edges at its ends (the cost is symmetric).
bool improve_two_opt(Path& path, const CostMatrix& c) {
  const std::size_t last = path.size() - 1;
  for (std::size_t i = 1; i < last; ++i) {
    for (std::size_t j = i + 1; j <= last; ++j) {
      double gain = c(path[i - 1], path[i]) - c(path[i - 1], path[j]);
      if (j < last) gain += c(path[j], path[j + 1]) - c(path[i], path[j + 1]);
      if (gain > kGainEpsilon_s) {
        std::reverse(path.begin() + static_cast<std::ptrdiff_t>(i),
                     path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        return true;
      }
    }
  }
  return false;
}

// Or-opt: take path[i..i+len-1] out and put it between two neighbours elsewhere, as it was or
// reversed.
bool improve_or_opt(Path& path, const CostMatrix& c) {
  const std::size_t last = path.size() - 1;
  for (std::size_t len = 1; len <= 3; ++len) {
    for (std::size_t i = 1; i + len - 1 <= last; ++i) {
      const std::size_t e = i + len - 1;
      const std::size_t front_node = path[i];
      const std::size_t back_node = path[e];
      double removed = c(path[i - 1], front_node);
      if (e < last) removed += c(back_node, path[e + 1]) - c(path[i - 1], path[e + 1]);
      Path rest(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(i));
      rest.insert(rest.end(), path.begin() + static_cast<std::ptrdiff_t>(e) + 1, path.end());
      for (std::size_t k = 0; k < rest.size(); ++k) {  // insert after rest[k]
        if (k == i - 1) continue;                      // where it came from
        const bool at_end = k + 1 == rest.size();
        for (int reversed = 0; reversed < 2; ++reversed) {
          const std::size_t head = reversed ? back_node : front_node;
          const std::size_t tail = reversed ? front_node : back_node;
          double added = c(rest[k], head);
          if (!at_end) added += c(tail, rest[k + 1]) - c(rest[k], rest[k + 1]);
          if (removed - added > kGainEpsilon_s) {
            Path segment(path.begin() + static_cast<std::ptrdiff_t>(i),
                         path.begin() + static_cast<std::ptrdiff_t>(e) + 1);
            if (reversed) std::reverse(segment.begin(), segment.end());
            rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(k) + 1, segment.begin(),
                        segment.end());
            path = std::move(rest);
            return true;
          }
        }
      }
    }
  }
  return false;
}

void improve(Path& path, const CostMatrix& c) {
  for (int applied = 0; applied < kMaxImprovements; ++applied) {
    if (!improve_two_opt(path, c) && !improve_or_opt(path, c)) return;
  }
}

}  // namespace

double path_move_time_s(const std::vector<drivers::Attitude>& attitudes,
                        const std::vector<std::size_t>& order, const drivers::Attitude& start,
                        const AxisLimitsSet& limits) {
  double total = 0.0;
  const drivers::Attitude* at = &start;
  for (std::size_t index : order) {
    total += move_time_s(*at, attitudes[index], limits);
    at = &attitudes[index];
  }
  return total;
}

std::vector<std::size_t> shortest_time_order(const std::vector<drivers::Attitude>& attitudes,
                                             const drivers::Attitude& start,
                                             const AxisLimitsSet& limits) {
  const std::size_t n = attitudes.size();
  std::vector<std::size_t> written(n);
  std::iota(written.begin(), written.end(), std::size_t{0});
  if (n < 2) return written;

  const CostMatrix c(attitudes, start, limits);
  Path as_written{0};
  for (std::size_t k = 1; k <= n; ++k) as_written.push_back(k);
  Path from_written = as_written;
  Path from_nearest = nearest_neighbour(n, c);
  improve(from_written, c);
  improve(from_nearest, c);
  const Path* best = &as_written;
  for (const Path* candidate : {&from_nearest, &from_written}) {
    if (path_cost(*candidate, c) < path_cost(*best, c) - kGainEpsilon_s) best = candidate;
  }
  std::vector<std::size_t> order;
  for (std::size_t k = 1; k < best->size(); ++k) order.push_back((*best)[k] - 1);
  return order;
}

}  // namespace rig::procedures
