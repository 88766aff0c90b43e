#include "rig/procedures/motion.h"

#include <algorithm>
#include <cmath>

namespace rig::procedures {

double axis_move_time_s(double distance_deg, const drivers::AxisLimits& limits) noexcept {
  const double d = std::abs(distance_deg);
  const double v = limits.max_rate_deg_s;
  const double a = limits.max_acceleration_deg_s2;
  if (d == 0.0) return 0.0;
  // Accelerating to v and braking from it covers v^2 / a degrees; a shorter move never gets
  // there and is two halves of constant acceleration: d / 2 = a t^2 / 8.
  if (d >= v * v / a) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

double axis_travel_deg(double from_deg, double to_deg, const drivers::AxisLimits& limits) noexcept {
  const double d = to_deg - from_deg;
  if (!limits.continuous) return d;
  double wrapped = std::remainder(d, 360.0);  // [-180, 180]
  if (wrapped == -180.0) wrapped = 180.0;     // one direction for the tie, so it is repeatable
  return wrapped;
}

double move_time_s(const drivers::Attitude& from, const drivers::Attitude& to,
                   const AxisLimitsSet& limits) noexcept {
  double slowest = 0.0;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const double travel = axis_travel_deg(from[axis], to[axis], limits[axis]);
    slowest = std::max(slowest, axis_move_time_s(travel, limits[axis]));
  }
  return slowest;
}

drivers::Attitude commanded_target(const drivers::Attitude& from_commanded,
                                   const drivers::Attitude& to,
                                   const AxisLimitsSet& limits) noexcept {
  drivers::Attitude out = to;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!limits[axis].continuous) continue;
    out[axis] =
        from_commanded[axis] + axis_travel_deg(from_commanded[axis], to[axis], limits[axis]);
  }
  return out;
}

}  // namespace rig::procedures
