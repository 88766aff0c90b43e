#include "rig/procedures/ordering.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "ordering_parts.h"

namespace rig::procedures {

namespace internal {
namespace {
// 2 000 nodes keep a 32 MB matrix; above that each cost is recomputed (a few ns).
constexpr std::size_t kMatrixMaxNodes = 2001;
}  // namespace

MoveCost::MoveCost(const std::vector<drivers::Attitude>& attitudes,
                   const drivers::Attitude& start, const AxisLimitsSet& limits)
    : limits_(limits), size_(attitudes.size() + 1) {
  nodes_.reserve(size_);
  nodes_.push_back(start);
  nodes_.insert(nodes_.end(), attitudes.begin(), attitudes.end());
  if (size_ > kMatrixMaxNodes) return;
  matrix_.assign(size_ * size_, 0.0);
  for (std::size_t i = 0; i < size_; ++i)
    for (std::size_t j = i + 1; j < size_; ++j)
      matrix_[i * size_ + j] = matrix_[j * size_ + i] = move_time_s(nodes_[i], nodes_[j], limits_);
}

double path_cost(const Path& path, const MoveCost& cost) {
  double total = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) total += cost(path[k - 1], path[k]);
  return total;
}
}  // namespace internal

namespace {
// Neighbour lists of this length find nearly every improving move of a full search
// (Johnson & McGeoch) at a fraction of its cost.
constexpr std::size_t kNeighbours = 12;
// Candidate moves evaluated per local search: about 3 s at 10 000 attitudes on the bench
// machine, and a local optimum long before that for a few hundred.
constexpr std::int64_t kMaxEvaluations = 40'000'000;

std::vector<std::size_t> to_order(const internal::Path& path) {
  std::vector<std::size_t> order;
  order.reserve(path.size() - 1);
  for (std::size_t k = 1; k < path.size(); ++k) order.push_back(path[k] - 1);
  return order;
}

internal::Path best_local_search(const internal::MoveCost& cost) {
  const std::size_t n = cost.nodes() - 1;
  const auto neighbours = internal::nearest_neighbours(cost, std::min(kNeighbours, n - 1));
  internal::Path as_written(n + 1);
  std::iota(as_written.begin(), as_written.end(), std::size_t{0});
  const internal::Path from_nearest = internal::improve_path(
      internal::nearest_neighbour_path(cost, neighbours), cost, neighbours, kMaxEvaluations / 2);
  const internal::Path from_written =
      internal::improve_path(as_written, cost, neighbours, kMaxEvaluations / 2);
  const internal::Path* best = &as_written;
  for (const internal::Path* candidate : {&from_nearest, &from_written}) {
    if (internal::path_cost(*candidate, cost) <
        internal::path_cost(*best, cost) - internal::kGainEpsilon_s)
      best = candidate;
  }
  return *best;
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
                                             const AxisLimitsSet& limits,
                                             OrderingMethod method) {
  const std::size_t n = attitudes.size();
  if (n < 2) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    return order;
  }
  const internal::MoveCost cost(attitudes, start, limits);
  if (method == OrderingMethod::kAuto && n <= kExactOrderingMax)
    return to_order(internal::exact_path(cost));
  return to_order(best_local_search(cost));
}

// Prim's algorithm on the complete graph of the start and the attitudes, O(n^2) without storing
// the graph.
double path_lower_bound_s(const std::vector<drivers::Attitude>& attitudes,
                          const drivers::Attitude& start, const AxisLimitsSet& limits) {
  std::vector<drivers::Attitude> nodes{start};
  nodes.insert(nodes.end(), attitudes.begin(), attitudes.end());
  std::vector<double> link(nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> in_tree(nodes.size(), false);
  link[0] = 0.0;
  double total = 0.0;
  for (std::size_t added = 0; added < nodes.size(); ++added) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (!in_tree[j] && link[j] < best) {
        best = link[j];
        next = j;
      }
    }
    in_tree[next] = true;
    total += best;
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (!in_tree[j]) link[j] = std::min(link[j], move_time_s(nodes[next], nodes[j], limits));
    }
  }
  return total;
}

}  // namespace rig::procedures
