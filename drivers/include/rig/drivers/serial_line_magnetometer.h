// A magnetometer that streams ASCII lines over RS-232 (like the FVM-400 of the paper).
// The profile gives the device and framing, a line pattern and a scale (nT per unit).
#pragma once

#include <optional>
#include <regex>
#include <string>
#include <string_view>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"
#include "rig/drivers/unique_fd.h"

namespace rig::drivers {

// An ECMAScript regex with named groups (?<x>...), (?<y>...), (?<z>...) and optionally
// (?<t>...) for the temperature in degrees Celsius. std::regex has no named groups, so the
// names are replaced by plain groups and their numbers remembered.
class LinePattern {
 public:
  struct Fields {
    std::array<double, 3> xyz{};
    std::optional<double> t;
  };

  // Throws std::invalid_argument naming what is wrong.
  explicit LinePattern(const std::string& pattern);
  // The numbers of a matching line (the whole line must match), else nullopt.
  std::optional<Fields> match(std::string_view line) const;

 private:
  std::regex regex_;
  std::array<std::size_t, 3> xyz_group_{};
  std::size_t t_group_ = 0;  // 0: none
};

class SerialLineMagnetometer final : public Magnetometer {
 public:
  explicit SerialLineMagnetometer(SerialLineMagnetometerProfile profile);
  ~SerialLineMagnetometer() override;
  SerialLineMagnetometer(const SerialLineMagnetometer&) = delete;
  SerialLineMagnetometer& operator=(const SerialLineMagnetometer&) = delete;

  // Opens the device and sets the framing (a pseudo-terminal accepts it too).
  void connect() override;
  // The next line that matches the pattern; other lines are skipped. DeviceError when none
  // arrives within the profile's read timeout.
  MagnetometerReading read() override;

 private:
  SerialLineMagnetometerProfile profile_;
  LinePattern pattern_;
  detail::UniqueFd fd_;  // the serial device, closed with the object
  std::string buffer_;  // bytes received after the last complete line
};

}  // namespace rig::drivers
