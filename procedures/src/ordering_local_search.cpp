// Local search for the open path: nearest-neighbour construction, then 2-opt and or-opt moves
// restricted to neighbour lists, with a queue of "dirty" nodes (don't-look bits): a node is
// looked at again only when one of its edges changed. Costs are symmetric, so reversing a
// stretch changes only the two edges at its ends.
#include <algorithm>
#include <deque>
#include <limits>
#include <utility>

#include "ordering_parts.h"

namespace rig::procedures::internal {

std::vector<std::vector<std::size_t>> nearest_neighbours(const MoveCost& cost, std::size_t k) {
  using Candidate = std::pair<double, std::size_t>;  // (cost, node): ties go to the lower node
  const std::size_t nodes = cost.nodes();
  std::vector<std::vector<Candidate>> heaps(nodes);  // max-heaps of the k best so far
  auto offer = [k](std::vector<Candidate>& heap, Candidate c) {
    if (heap.size() < k) {
      heap.push_back(c);
      std::push_heap(heap.begin(), heap.end());
    } else if (c < heap.front()) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = c;
      std::push_heap(heap.begin(), heap.end());
    }
  };
  for (std::size_t i = 0; i < nodes; ++i) {
    for (std::size_t j = std::max<std::size_t>(i + 1, 1); j < nodes; ++j) {
      const double c = cost(i, j);
      offer(heaps[i], {c, j});
      if (i != 0) offer(heaps[j], {c, i});  // the start is nobody's neighbour: it never moves
    }
  }
  std::vector<std::vector<std::size_t>> out(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    std::sort(heaps[i].begin(), heaps[i].end());
    for (const Candidate& c : heaps[i]) out[i].push_back(c.second);
  }
  return out;
}

Path nearest_neighbour_path(const MoveCost& cost,
                            const std::vector<std::vector<std::size_t>>& neighbours) {
  const std::size_t nodes = cost.nodes();
  std::vector<std::size_t> remaining(nodes - 1), where(nodes, 0);
  for (std::size_t k = 0; k + 1 < nodes; ++k) {
    remaining[k] = k + 1;
    where[k + 1] = k;
  }
  auto take = [&](std::size_t node) {
    const std::size_t slot = where[node];
    remaining[slot] = remaining.back();
    where[remaining[slot]] = slot;
    remaining.pop_back();
    where[node] = nodes;  // taken
  };
  Path path{0};
  while (!remaining.empty()) {
    const std::size_t at = path.back();
    std::size_t next = nodes;
    for (std::size_t candidate : neighbours[at]) {
      if (where[candidate] != nodes) {
        next = candidate;
        break;
      }
    }
    if (next == nodes) {  // every listed neighbour is taken: look at all that remain
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t candidate : remaining) {
        const double c = cost(at, candidate);
        if (c < best || (c == best && candidate < next)) {
          best = c;
          next = candidate;
        }
      }
    }
    take(next);
    path.push_back(next);
  }
  return path;
}

namespace {

class LocalSearch {
 public:
  LocalSearch(Path path, const MoveCost& cost,
              const std::vector<std::vector<std::size_t>>& neighbours, std::int64_t budget)
      : path_(std::move(path)), pos_(path_.size()), cost_(cost), neighbours_(neighbours),
        budget_(budget), queued_(path_.size(), false) {
    for (std::size_t k = 0; k < path_.size(); ++k) {
      pos_[path_[k]] = k;
      push(path_[k]);
    }
  }

  Path run() {
    while (!queue_.empty() && budget_ > 0) {
      const std::size_t node = queue_.front();
      queue_.pop_front();
      queued_[node] = false;
      if (two_opt(node) || or_opt(node)) push(node);
    }
    return std::move(path_);
  }

 private:
  std::size_t last() const { return path_.size() - 1; }
  double c(std::size_t a, std::size_t b) const { return cost_(a, b); }

  void push(std::size_t node) {
    if (queued_[node]) return;
    queued_[node] = true;
    queue_.push_back(node);
  }
  void push_at(std::size_t position) {
    if (position <= last()) push(path_[position]);
  }

  // Reversing path[x..y] (1 <= x < y): the edges (x-1, x) and (y, y+1) become (x-1, y), (x, y+1).
  double reversal_gain(std::size_t x, std::size_t y) {
    --budget_;
    double gain = c(path_[x - 1], path_[x]) - c(path_[x - 1], path_[y]);
    if (y < last()) gain += c(path_[y], path_[y + 1]) - c(path_[x], path_[y + 1]);
    return gain;
  }

  bool try_reversal(std::size_t x, std::size_t y) {
    if (x < 1 || x >= y || reversal_gain(x, y) <= kGainEpsilon_s) return false;
    for (std::size_t p : {x - 1, x, y, y + 1}) push_at(p);
    std::reverse(path_.begin() + static_cast<std::ptrdiff_t>(x),
                 path_.begin() + static_cast<std::ptrdiff_t>(y) + 1);
    for (std::size_t k = x; k <= y; ++k) pos_[path_[k]] = k;
    return true;
  }

  // New edge (node, t3) in place of the node's edge to its successor, then to its predecessor.
  bool two_opt(std::size_t node) {
    const std::size_t i = pos_[node];
    if (i + 1 < last() && try_reversal(i + 1, last())) return true;  // the free end
    for (std::size_t t3 : neighbours_[node]) {
      const std::size_t j = pos_[t3];
      const bool shorter_than_next = i < last() && c(node, t3) < c(node, path_[i + 1]);
      const bool shorter_than_prev = i >= 1 && c(node, t3) < c(node, path_[i - 1]);
      if (!shorter_than_next && !shorter_than_prev) break;  // the lists are nearest first
      if (shorter_than_next && (j > i ? try_reversal(i + 1, j) : try_reversal(j + 1, i)))
        return true;
      if (shorter_than_prev && (j < i ? try_reversal(j, i - 1) : try_reversal(i, j - 1)))
        return true;
    }
    return false;
  }

  // Moving path[i..e] to after position k, as it was or reversed.
  bool or_opt(std::size_t node) {
    const std::size_t i = pos_[node];
    if (i == 0) return false;
    for (std::size_t length = 1; length <= 3 && i + length - 1 <= last(); ++length) {
      const std::size_t e = i + length - 1;
      double removed = c(path_[i - 1], path_[i]);
      if (e < last()) removed += c(path_[e], path_[e + 1]) - c(path_[i - 1], path_[e + 1]);
      const std::size_t ends[2] = {i, e};
      for (std::size_t side = 0; side < (i == e ? 1u : 2u); ++side) {
        const std::size_t end = ends[side];
        for (std::size_t t3 : neighbours_[path_[end]]) {
          if (c(path_[end], t3) >= removed) break;
          const std::size_t j = pos_[t3];
          // t3 before the segment's end node: insert after j; or after it: insert before j.
          for (std::size_t k : {j, j - 1}) {
            if (k + 1 >= i && k <= e) continue;  // inside or next to the segment itself
            const bool reversed = (k == j) != (end == i);
            if (try_move(i, e, k, reversed, removed)) return true;
          }
        }
      }
    }
    return false;
  }

  bool try_move(std::size_t i, std::size_t e, std::size_t k, bool reversed, double removed) {
    --budget_;
    const std::size_t head = reversed ? path_[e] : path_[i];
    const std::size_t tail = reversed ? path_[i] : path_[e];
    double added = c(path_[k], head);
    if (k < last()) added += c(tail, path_[k + 1]) - c(path_[k], path_[k + 1]);
    if (removed - added <= kGainEpsilon_s) return false;
    for (std::size_t p : {i - 1, i, e, e + 1, k, k + 1}) push_at(p);
    const auto at = [this](std::size_t p) { return path_.begin() + static_cast<std::ptrdiff_t>(p); };
    const std::size_t length = e - i + 1;
    std::size_t first = 0, from = 0, to = 0;  // where the segment lands; the range that moved
    if (k > e) {
      std::rotate(at(i), at(e + 1), at(k + 1));
      first = k + 1 - length;
      from = i;
      to = k;
    } else {
      std::rotate(at(k + 1), at(i), at(e + 1));
      first = k + 1;
      from = k + 1;
      to = e;
    }
    if (reversed) std::reverse(at(first), at(first + length));
    for (std::size_t p = from; p <= to; ++p) pos_[path_[p]] = p;
    return true;
  }

  Path path_;
  std::vector<std::size_t> pos_;  // position of each node in path_
  const MoveCost& cost_;
  const std::vector<std::vector<std::size_t>>& neighbours_;
  std::int64_t budget_;
  std::deque<std::size_t> queue_;
  std::vector<bool> queued_;
};

}  // namespace

Path improve_path(Path initial, const MoveCost& cost,
                  const std::vector<std::vector<std::size_t>>& neighbours,
                  std::int64_t max_evaluations) {
  return LocalSearch(std::move(initial), cost, neighbours, max_evaluations).run();
}

}  // namespace rig::procedures::internal
