// `rig probe`: first contact with a rig. Turntable status and position, a few magnetometer
// readings and their noise (with the sensor's temperature), the thermal chamber's temperature
// and setpoint, the fixture outputs. Moves nothing, sets nothing.
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/drivers/chamber.h"
#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"
#include "rig/solver/allan.h"

namespace rig::app {

// The profile's [reference_magnetometer] (issue 28): a few readings, their mean and spread.
struct ReferenceProbe {
  std::vector<drivers::MagnetometerReading> readings;
  std::array<double, 3> mean_nT{};
  std::array<double, 3> stddev_nT{};
  double total_mean_nT = 0.0;
};

struct ProbeResult {
  std::string rig;
  drivers::TurntableStatus turntable;
  std::vector<drivers::MagnetometerReading> readings;
  std::array<double, 3> mean_nT{};
  std::array<double, 3> stddev_nT{};  // sample standard deviation per axis
  double total_mean_nT = 0.0;
  // The noise model at rest per axis (issue 27): the Allan deviation of the samples, the white
  // sigma and the averaging floor the profile's [magnetometer] noise_nT and
  // averaging_floor_nT take (rig probe --noise prints them to paste).
  std::array<std::vector<solver::AllanPoint>, 3> allan{};
  std::array<solver::AxisNoise, 3> noise{};
  std::optional<drivers::ChamberReading> chamber;     // when the profile has a [chamber]
  std::vector<std::pair<std::string, bool>> fixture;  // output, on
  std::vector<drivers::FlagLocation> status_sources;  // where each status flag was read
  std::optional<ReferenceProbe> reference;            // when the profile has one
};

ProbeResult probe_rig(const drivers::RigProfile& profile, int samples);
nlohmann::json probe_json(const ProbeResult& probe);

}  // namespace rig::app
