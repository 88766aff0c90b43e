// Summary statistics of total-field errors (the paper's Table 2 figure of merit).
#include "rig/solver/statistics.h"

#include <algorithm>
#include <cmath>

namespace rig::solver {

ErrorStats summarize(std::span<const double> errors_nT) {
  ErrorAccumulator all;
  for (const double e : errors_nT) all.add(e);
  return all.stats();
}

ErrorStats ErrorAccumulator::stats() const {
  ErrorStats stats;
  if (n_ == 0) return stats;
  stats.n = static_cast<int>(n_);
  stats.min = min_;
  stats.max = max_;
  const double n = static_cast<double>(n_);
  stats.mean = sum_ / n;
  stats.rms = std::sqrt(sum_squares_ / n);
  stats.max_abs = std::max(std::abs(stats.min), std::abs(stats.max));
  return stats;
}

}  // namespace rig::solver
