// Held-Karp for the open path with a fixed start: best[S][j] is the shortest path from the
// start through exactly the attitude set S, ending at j; best[S + k][k] = min over j of
// best[S][j] + cost(j, k). Ties keep the lower j, so the result is repeatable.
#include <cstdint>
#include <limits>

#include "ordering_parts.h"
#include "rig/procedures/ordering.h"

namespace rig::procedures::internal {

Path exact_path(const MoveCost& cost) {
  const std::size_t n = cost.nodes() - 1;  // attitudes: bit j of a set is node j + 1
  const std::size_t sets = std::size_t{1} << n;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<double> best(sets * n, kNone);
  std::vector<std::uint8_t> before(sets * n, 0);
  static_assert(kExactOrderingMax < 256, "before[] holds an attitude index in a byte");
  for (std::size_t j = 0; j < n; ++j) best[(std::size_t{1} << j) * n + j] = cost(0, j + 1);
  for (std::size_t set = 1; set < sets; ++set) {
    for (std::size_t j = 0; j < n; ++j) {
      const double here = best[set * n + j];
      if (here == kNone) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (set & (std::size_t{1} << k)) continue;
        const std::size_t next = (set | (std::size_t{1} << k)) * n + k;
        const double via = here + cost(j + 1, k + 1);
        if (via < best[next]) {
          best[next] = via;
          before[next] = static_cast<std::uint8_t>(j);
        }
      }
    }
  }
  std::size_t set = sets - 1, end = 0;
  for (std::size_t j = 1; j < n; ++j)
    if (best[set * n + j] < best[set * n + end]) end = j;
  Path path(n + 1, 0);
  for (std::size_t k = n; k >= 1; --k) {
    path[k] = end + 1;
    const std::size_t previous = before[set * n + end];
    set &= ~(std::size_t{1} << end);
    end = previous;
  }
  return path;
}

}  // namespace rig::procedures::internal
