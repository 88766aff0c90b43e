// Linear axes: a scale from data to picture and "nice" ticks, steps of 1, 2 or 5 times a power
// of ten (Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990, with the step chosen
// as the smallest nice number not below range / target count).
#pragma once

#include <string>
#include <vector>

namespace rig::plot {

// Maps [domain_from, domain_to] linearly onto [range_from, range_to] (either may be
// descending: an SVG y axis is). A zero-width domain maps everything to the range's middle.
class LinearScale {
 public:
  LinearScale() = default;
  LinearScale(double domain_from, double domain_to, double range_from, double range_to);
  double operator()(double value) const;
  double domain_from() const { return d0_; }
  double domain_to() const { return d1_; }

 private:
  double d0_ = 0, d1_ = 1, r0_ = 0, r1_ = 1;
};

struct Ticks {
  double step = 1;
  int decimals = 0;            // digits after the point that tell the ticks apart
  std::vector<double> values;  // ascending; the first <= lo and the last >= hi
};

// Ticks at the multiples of a nice step that cover [lo, hi] (the arguments may come in either
// order) with about `target_count` intervals: step = the smallest of 1, 2, 5 x 10^k not below
// (hi - lo) / target_count. A zero-width range is widened to one unit of its magnitude around
// it (e.g. [0, 0] -> [-1, 1]); non-finite bounds give the ticks of [0, 1].
Ticks nice_ticks(double lo, double hi, int target_count = 5);

// A tick's text with the ticks' decimals; "-0" is written "0"; a minus is U+2212.
std::string tick_label(double value, const Ticks& ticks);

}  // namespace rig::plot
