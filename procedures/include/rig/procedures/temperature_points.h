// Temperature points (issue 31): how a step at a point is named, and how long reaching and
// soaking at a point takes, from the profile's chamber (its ramp limit and lags).
#pragma once

#include <optional>
#include <string>

#include "rig/drivers/profile.h"

namespace rig::procedures {

// "A1@-20C": the step `label` at temperature point `point_c`. The phases keep their names, so
// that a reference and a carrier step at one point pair by label as at a single temperature,
// and a resume finds each point's own steps.
std::string point_label(const std::string& label, double point_c);
// The point of a label point_label() made ("A1@-20C" -> -20); nullopt for a label without one.
std::optional<double> label_point(const std::string& label);

// Seconds from the setpoint written (the chamber's air and the sensor at `from_c`, settled) to
// the soak rule met at `to_c`: the ramp at the chamber's limit, the air's and the sensor's
// first-order lags (ChamberProfile::lag_s, sensor_lag_s) until both stay within the rule's
// band, then the rule's hold.
double soak_estimate_s(const drivers::ChamberProfile& chamber, double from_c, double to_c,
                       const drivers::SoakRule& rule);

// Where the ETA assumes the chamber starts: a lab's room.
inline constexpr double kRoomTemperatureC = 20.0;

}  // namespace rig::procedures
