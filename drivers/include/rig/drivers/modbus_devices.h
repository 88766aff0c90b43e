// The Modbus drivers: a turntable, a magnetometer and a fixture described by a RigProfile,
// over Modbus TCP or RTU. Each owns its own connection (one libmodbus context each).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {

namespace detail {
class ModbusConnection;
}

class ModbusTurntable final : public Turntable {
 public:
  explicit ModbusTurntable(const RigProfile& profile);
  // Stops the turntable when a move or homing was commanded and not stopped since.
  ~ModbusTurntable() override;

  void connect() override;
  void enable() override;
  void disable() override;
  void home() override;
  void move_to(const Attitude& target, const Rates& rates = {}) override;
  bool stop() noexcept override;
  void reset_fault() override;
  TurntableStatus status() override;
  const std::array<AxisLimits, 3>& limits() const noexcept override { return profile_.limits; }
  StatusTiming timing() const noexcept override { return profile_.timing; }

 private:
  using Predicate = std::function<bool(const TurntableStatus&)>;
  void command(TableCommand c, const char* function);
  bool try_command(TableCommand c) noexcept;  // one attempt, for stop()
  // Polls the status after a command until it shows it (turntable.confirm_timeout_ms).
  TurntableStatus confirm(const char* function, const Predicate& shown, const Predicate& settled,
                          bool fault_expected);
  // DeviceFault when the status shows a fault or e-stop.
  void throw_if_faulted(const TurntableStatus& s, const char* function) const;
  // One stop attempt: the command written once, then the status polled until every axis is at
  // rest (true), a read fails, the confirm timeout passes or `deadline` (false).
  bool stop_once(Clock::time_point deadline) noexcept;
  // status() with single-attempt reads, for stop(); nullopt when the read fails.
  std::optional<TurntableStatus> try_status() noexcept;
  std::vector<const Register*> status_registers() const;
  TurntableStatus decode_status(const std::vector<std::vector<std::uint16_t>>& words) const;

  TurntableProfile profile_;
  std::unique_ptr<detail::ModbusConnection> link_;
  bool motion_commanded_ = false;
};

class ModbusMagnetometer final : public Magnetometer {
 public:
  explicit ModbusMagnetometer(const RigProfile& profile);
  // `device` names it in errors ("reference magnetometer"); it must outlive the driver.
  ModbusMagnetometer(const Connection& connection, const ModbusMagnetometerProfile& sensor,
                     const char* device);
  ~ModbusMagnetometer() override;
  void connect() override;
  MagnetometerReading read() override;

 private:
  ModbusMagnetometerProfile profile_;
  const char* device_;
  std::unique_ptr<detail::ModbusConnection> link_;
  std::optional<std::uint64_t> last_sample_;
};

class ModbusFixture final : public Fixture {
 public:
  explicit ModbusFixture(const RigProfile& profile);
  ~ModbusFixture() override;
  void connect() override;
  std::vector<std::string> outputs() const override;
  void set(const std::string& output, bool on) override;
  bool get(const std::string& output) override;

 private:
  int coil(const std::string& output) const;

  FixtureProfile profile_;
  std::unique_ptr<detail::ModbusConnection> link_;
};

// The driver the profile asks for (Modbus or serial-line magnetometer).
std::unique_ptr<Turntable> make_turntable(const RigProfile& profile);
std::unique_ptr<Magnetometer> make_magnetometer(const RigProfile& profile);
std::unique_ptr<Fixture> make_fixture(const RigProfile& profile);
// The profile's [reference_magnetometer] (reference_magnetometer.cpp); none without one.
std::unique_ptr<Magnetometer> make_reference_magnetometer(const RigProfile& profile);

}  // namespace rig::drivers
