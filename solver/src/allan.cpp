#include "rig/solver/allan.h"

#include <cmath>

namespace rig::solver {

std::vector<AllanPoint> allan_deviation(std::span<const double> samples) {
  const std::size_t n = samples.size();
  std::vector<AllanPoint> curve;
  if (n < 3) return curve;
  // Prefix sums make each mean of m samples O(1): every length costs one pass.
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + samples[i];
  for (std::size_t m = 1; 3 * m <= n; m *= 2) {
    double squares = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i + 2 * m <= n; ++i) {
      const double first = (prefix[i + m] - prefix[i]) / static_cast<double>(m);
      const double second = (prefix[i + 2 * m] - prefix[i + m]) / static_cast<double>(m);
      squares += (second - first) * (second - first);
      ++count;
    }
    curve.push_back({static_cast<int>(m), std::sqrt(squares / (2.0 * static_cast<double>(count)))});
  }
  return curve;
}

AxisNoise axis_noise(const std::vector<AllanPoint>& curve) {
  AxisNoise out;
  if (curve.empty()) return out;
  out.white = curve.front().deviation;
  std::size_t lowest = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].deviation < curve[lowest].deviation) lowest = k;
  if (lowest + 1 < curve.size()) {  // it rises after the minimum: averaging longer stops helping
    out.floor = curve[lowest].deviation;
    out.floor_samples = curve[lowest].samples;
  }
  return out;
}

}  // namespace rig::solver
