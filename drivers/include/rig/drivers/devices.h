// One interface per device kind (STYLE.md rule 2). The run engine takes a Turntable& and a
// Magnetometer&, never a concrete driver; the Modbus drivers, the serial-line magnetometer and
// any test double implement these.
//
// None of these objects is thread-safe: each owns its own connection (one libmodbus context
// per thread), so use one per thread.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/kinematics.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {

using Clock = std::chrono::steady_clock;

struct AxisStatus {
  double position_deg = 0.0;  // measured angle
  bool moving = false;
  bool in_position = false;
  bool homed = false;
  bool limit = false;  // a limit switch is active
};

struct TurntableStatus {
  std::array<AxisStatus, 3> axes;  // outer (phi), middle (gamma), inner (theta)
  bool enabled = false;
  bool fault = false;
  bool estop = false;
  std::uint16_t fault_code = 0;

  Attitude measured() const noexcept {
    return {axes[0].position_deg, axes[1].position_deg, axes[2].position_deg};
  }
  bool all_in_position() const noexcept;
  bool all_homed() const noexcept;
  bool any_moving() const noexcept;
};

// Per-axis commanded rates in deg/s; nullopt means the axis' profile maximum.
using Rates = std::array<std::optional<double>, 3>;

// Commands that change the device's state (enable, disable, home, reset_fault) return once the
// status shows them, within the profile's confirm timeout (stop() says whether it could confirm
// instead of throwing); home() and move_to() return once the motion is commanded, and
// wait_homed() / wait_in_position() wait for it to end.
class Turntable {
 public:
  virtual ~Turntable() = default;
  virtual void connect() = 0;
  virtual void enable() = 0;
  virtual void disable() = 0;
  virtual void home() = 0;  // starts homing; wait_homed() waits for it
  // Starts a move. Refused with LimitError, before anything is written, when a target is
  // outside the axis' limits or a rate above its maximum; DeviceFault on fault or e-stop.
  virtual void move_to(const Attitude& target, const Rates& rates = {}) = 0;
  // Commands every axis to stop and waits for the device to show it. Never throws, so it is
  // safe on every exit path: true once the status shows every axis at rest; false when that
  // could not be confirmed within a bounded time (the profile's turntable.stop_timeout_ms for
  // the Modbus driver, which keeps re-sending the command and reconnecting until then).
  virtual bool stop() noexcept = 0;
  virtual void reset_fault() = 0;
  virtual TurntableStatus status() = 0;
  virtual const std::array<AxisLimits, 3>& limits() const noexcept = 0;
  // How the device shows commands in its status (the profile's); immediate by default.
  virtual StatusTiming timing() const noexcept { return {}; }
};

struct MagnetometerReading {
  Clock::time_point time;               // when the reading arrived (steady clock)
  std::array<double, 3> field_nt{};     // sensor x, y, z
  std::optional<double> temperature_c;  // when the instrument reports one
  std::optional<std::uint64_t> sample;  // the instrument's sample counter, when it has one
};

class Magnetometer {
 public:
  virtual ~Magnetometer() = default;
  virtual void connect() = 0;
  // One new reading. An instrument with a sample counter is never read twice for the same
  // sample: this waits for the counter to change.
  virtual MagnetometerReading read() = 0;
};

class Fixture {
 public:
  virtual ~Fixture() = default;
  virtual void connect() = 0;
  virtual std::vector<std::string> outputs() const = 0;
  // Unknown names throw LimitError before anything is written.
  virtual void set(const std::string& output, bool on) = 0;
  virtual bool get(const std::string& output) = 0;
};

// measured - target in degrees; on a continuous axis reduced to [-180, 180] (a device may report
// the heading in [0, 360) or unwrapped).
double angle_error(const AxisLimits& limits, double measured_deg, double target_deg) noexcept;

// Judges a commanded move from successive statuses. Done when the device says every axis is in
// position, none moves, and each measured angle is within its in-position window of the target
// (angle_error). A device that holds still "in position" off the target for longer than its
// confirm timeout will not get there: done() throws DeviceError naming the axis and the miss.
class MoveCheck {
 public:
  MoveCheck(const std::array<AxisLimits, 3>& limits, StatusTiming timing, const Attitude& target);
  bool done(const TurntableStatus& status, Clock::time_point now);
  // "phi at 323.780 deg, -2.000 deg from 325.780 (window 0.010)"; empty when on target.
  std::string miss(const TurntableStatus& status) const;
  // Why the move is not done yet, for a timeout message: "phi still moving", or miss().
  std::string pending(const TurntableStatus& status) const;

 private:
  std::array<AxisLimits, 3> limits_;
  StatusTiming timing_;
  Attitude target_;
  std::optional<Clock::time_point> off_target_since_;
};

// Polls until the move to `target` is done (MoveCheck). Throws DeviceFault on fault or e-stop
// and DeviceError on timeout or a stop off target; the turntable is commanded to stop before
// either is thrown. `on_poll` runs before every status read: whatever it throws (a Ctrl-C
// flag, an operator's abort) propagates too, after the stop, so that a wait can be
// interrupted within one poll period.
TurntableStatus wait_in_position(Turntable& turntable, const Attitude& target,
                                 Clock::duration timeout,
                                 Clock::duration poll = std::chrono::milliseconds(5),
                                 const std::function<void()>& on_poll = {});
// Same for homing: every axis homed and none moving.
TurntableStatus wait_homed(Turntable& turntable, Clock::duration timeout,
                           Clock::duration poll = std::chrono::milliseconds(5),
                           const std::function<void()>& on_poll = {});

// Throws LimitError when an attitude or rates break the profile limits (what move_to checks).
void check_move(const std::array<AxisLimits, 3>& limits, const Attitude& target,
                const Rates& rates);

}  // namespace rig::drivers
