// Errors by kind (STYLE.md rule 5, after libfranka's exception.h): one root, subclasses that
// carry what a person needs to act. The CLI maps them to exit statuses in one place:
//   ProfileError, LimitError -> 2 (bad input), DeviceFault -> 3, other DeviceError -> 1.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rig::drivers {

// Root of every exception thrown by rig::drivers.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A rig profile or simulator truth file is wrong. what() is "file:line: what is wrong", or
// "file:line:column: what is wrong" for a syntax error; when a file has several problems, one
// such line for each (file(), line() and message() are the first's, problems() has them all).
class ProfileError : public Error {
 public:
  ProfileError(std::string file, int line, const std::string& message);
  ProfileError(std::string file, int line, int column, const std::string& message);
  explicit ProfileError(std::vector<ProfileError> problems);  // at least one
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }  // 0 when the problem has no single line
  int column() const noexcept { return column_; }  // 0 unless a syntax error
  const std::string& message() const noexcept { return message_; }
  const std::vector<ProfileError>& problems() const noexcept { return problems_; }

 private:
  std::string file_;
  int line_;
  int column_ = 0;
  std::string message_;
  std::vector<ProfileError> problems_;
};

// The caller asked for something the profile forbids (target outside the limits, rate above
// the maximum, an unknown fixture output). Thrown before anything is written to the device.
class LimitError : public Error {
 public:
  using Error::Error;
};

// A device did not do what was asked: I/O failure after the bounded retries, a Modbus
// exception response, a timeout waiting for a state. Names the device, the function and,
// where there is one, the register address.
class DeviceError : public Error {
 public:
  DeviceError(std::string device, std::string function, std::optional<int> register_address,
              const std::string& message);
  const std::string& device() const noexcept { return device_; }
  const std::string& function() const noexcept { return function_; }
  std::optional<int> register_address() const noexcept { return register_; }

 private:
  std::string device_;
  std::string function_;
  std::optional<int> register_;
};

// A connection to a device could not be made (after the bounded retries). what() names the
// endpoint (host:port or the serial device) and the cause. Not a fault: exit status 1.
class ConnectionError : public DeviceError {
 public:
  ConnectionError(std::string device, std::string endpoint, const std::string& cause);
  const std::string& endpoint() const noexcept { return endpoint_; }

 private:
  std::string endpoint_;
};

// The turntable reports a fault or its emergency stop: the run must stop (exit status 3).
class DeviceFault : public DeviceError {
 public:
  enum class Kind { kFault, kEmergencyStop };
  DeviceFault(std::string device, std::string function, Kind kind, std::uint16_t fault_code);
  Kind kind() const noexcept { return kind_; }
  std::uint16_t fault_code() const noexcept { return fault_code_; }

 private:
  Kind kind_;
  std::uint16_t fault_code_;
};

}  // namespace rig::drivers
