// Summary statistics of total-field errors (the paper's Table 2 figure of merit).
#include "rig/solver/statistics.h"

#include <algorithm>
#include <cmath>

namespace rig::solver {

ErrorStats summarize(std::span<const double> errors_nT) {
  ErrorStats stats;
  if (errors_nT.empty()) return stats;
  stats.n = static_cast<int>(errors_nT.size());
  stats.min = errors_nT.front();
  stats.max = errors_nT.front();
  double sum = 0;
  double sum_squares = 0;
  for (const double e : errors_nT) {
    stats.min = std::min(stats.min, e);
    stats.max = std::max(stats.max, e);
    sum += e;
    sum_squares += e * e;
  }
  const double n = static_cast<double>(errors_nT.size());
  stats.mean = sum / n;
  stats.rms = std::sqrt(sum_squares / n);
  stats.max_abs = std::max(std::abs(stats.min), std::abs(stats.max));
  return stats;
}

}  // namespace rig::solver
