// The planner's motion model: how long the turntable takes to go from one attitude to another.
//
// Each axis follows a trapezoidal velocity profile: accelerate at its maximum acceleration a up
// to its maximum rate v, cruise, decelerate. A move of d degrees takes
//     t = d / v + v / a        when d >= v^2 / a (it reaches the maximum rate),
//     t = 2 sqrt(d / a)        otherwise (a triangular profile: it never does).
// The axes move together, so a move lasts as long as its slowest axis. A continuous axis may
// go either way round and takes the shorter one (|d| <= 180).
#pragma once

#include <array>

#include "rig/drivers/kinematics.h"
#include "rig/drivers/profile.h"

namespace rig::procedures {

using AxisLimitsSet = std::array<drivers::AxisLimits, 3>;  // outer, middle, inner

// Seconds for one axis to travel `distance_deg` (sign ignored) from rest to rest.
double axis_move_time_s(double distance_deg, const drivers::AxisLimits& limits) noexcept;

// The signed travel the axis makes from `from_deg` to `to_deg`: to - from, or for a continuous
// axis the shortest way round, in (-180, 180].
double axis_travel_deg(double from_deg, double to_deg, const drivers::AxisLimits& limits) noexcept;

// Seconds from `from` to `to`: the slowest axis' time.
double move_time_s(const drivers::Attitude& from, const drivers::Attitude& to,
                   const AxisLimitsSet& limits) noexcept;

// The angles to command so that the table takes the path the model assumed: `to`, except
// that a continuous axis goes from `from_commanded` by the shortest travel (so its commanded
// angle may leave [0, 360)).
drivers::Attitude commanded_target(const drivers::Attitude& from_commanded,
                                   const drivers::Attitude& to,
                                   const AxisLimitsSet& limits) noexcept;

}  // namespace rig::procedures
