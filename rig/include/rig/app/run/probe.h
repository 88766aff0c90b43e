// `rig probe`: first contact with a rig. Turntable status and position, a few magnetometer
// readings and their noise, the fixture outputs. Moves nothing.
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"

namespace rig::app {

struct ProbeResult {
  std::string rig;
  drivers::TurntableStatus turntable;
  std::vector<drivers::MagnetometerReading> readings;
  std::array<double, 3> mean_nT{};
  std::array<double, 3> stddev_nT{};  // sample standard deviation per axis
  double total_mean_nT = 0.0;
  std::vector<std::pair<std::string, bool>> fixture;  // output, on
  std::vector<drivers::FlagLocation> status_sources;  // where each status flag was read
};

ProbeResult probe_rig(const drivers::RigProfile& profile, int samples);
nlohmann::json probe_json(const ProbeResult& probe);

}  // namespace rig::app
