#include "rig/plot/axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rig::plot {

LinearScale::LinearScale(double domain_from, double domain_to, double range_from, double range_to)
    : d0_(domain_from), d1_(domain_to), r0_(range_from), r1_(range_to) {}

double LinearScale::operator()(double value) const {
  if (d1_ == d0_) return 0.5 * (r0_ + r1_);
  return r0_ + (value - d0_) * (r1_ - r0_) / (d1_ - d0_);
}

Ticks nice_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) {
    const double unit = lo == 0 ? 1 : std::pow(10.0, std::floor(std::log10(std::abs(lo))));
    lo -= unit;
    hi += unit;
  }
  target_count = std::max(1, target_count);
  const double raw = (hi - lo) / target_count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;  // in [1, 10)
  // 1.0000000001 and the like from the division count as 1: compare with a relative slack.
  constexpr double kSlack = 1e-9;
  const double nice = fraction <= 1 + kSlack   ? 1
                      : fraction <= 2 + kSlack ? 2
                      : fraction <= 5 + kSlack ? 5
                                               : 10;
  Ticks ticks;
  ticks.step = nice * magnitude;
  ticks.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(ticks.step) + kSlack)));
  // Indices of the first and last multiples, so that each value is index * step (no running
  // sum: 0.1 + 0.1 + 0.1 drifts).
  const auto first = static_cast<long long>(std::floor(lo / ticks.step + kSlack));
  const auto last = static_cast<long long>(std::ceil(hi / ticks.step - kSlack));
  for (long long i = first; i <= last; ++i) {
    double v = static_cast<double>(i) * ticks.step;
    if (std::abs(v) < ticks.step * 1e-9) v = 0;
    ticks.values.push_back(v);
  }
  return ticks;
}

std::string tick_label(double value, const Ticks& ticks) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", ticks.decimals, value);
  std::string out = text;
  if (out.front() != '-') return out;
  if (out.find_first_not_of("-0.") == std::string::npos) return out.substr(1);  // "-0.0"
  return "\xE2\x88\x92" + out.substr(1);
}

}  // namespace rig::plot
