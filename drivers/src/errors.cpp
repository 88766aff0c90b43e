#include "rig/drivers/errors.h"

#include <utility>

namespace rig::drivers {

namespace {

std::string located(const std::string& file, int line, int column, const std::string& message) {
  if (line > 0 && column > 0) {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  return file + ": " + message;
}

std::string device_message(const std::string& device, const std::string& function,
                           std::optional<int> reg, const std::string& message) {
  std::string text = device + ": " + function;
  if (reg) text += " register " + std::to_string(*reg);
  return text + ": " + message;
}

std::string fault_message(DeviceFault::Kind kind, std::uint16_t code) {
  if (kind == DeviceFault::Kind::kEmergencyStop) return "emergency stop is active";
  return "turntable fault (code " + std::to_string(code) + ")";
}

std::string joined(const std::vector<ProfileError>& problems) {
  std::string text;
  for (const auto& p : problems) text += (text.empty() ? "" : "\n") + std::string(p.what());
  return text;
}

}  // namespace

ProfileError::ProfileError(std::string file, int line, const std::string& message)
    : ProfileError(std::move(file), line, 0, message) {}

ProfileError::ProfileError(std::string file, int line, int column, const std::string& message)
    : Error(located(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(message) {
  problems_.push_back(*this);
}

ProfileError::ProfileError(std::vector<ProfileError> problems)
    : Error(joined(problems)),
      file_(problems.at(0).file()),
      line_(problems.front().line()),
      column_(problems.front().column()),
      message_(problems.front().message()),
      problems_(std::move(problems)) {}

ConnectionError::ConnectionError(std::string device, std::string endpoint,
                                 const std::string& cause)
    : DeviceError(std::move(device), "connect", std::nullopt,
                  "cannot connect to " + endpoint + ": " + cause),
      endpoint_(std::move(endpoint)) {}

DeviceError::DeviceError(std::string device, std::string function,
                         std::optional<int> register_address, const std::string& message)
    : Error(device_message(device, function, register_address, message)),
      device_(std::move(device)),
      function_(std::move(function)),
      register_(register_address) {}

DeviceFault::DeviceFault(std::string device, std::string function, Kind kind,
                         std::uint16_t fault_code)
    : DeviceError(std::move(device), std::move(function), std::nullopt,
                  fault_message(kind, fault_code)),
      kind_(kind),
      fault_code_(fault_code) {}

}  // namespace rig::drivers
