#include "rig/drivers/devices.h"

#include <cmath>
#include <sstream>
#include <thread>

#include "rig/drivers/errors.h"

namespace rig::drivers {

bool TurntableStatus::all_in_position() const noexcept {
  for (const auto& a : axes) {
    if (!a.in_position || a.moving) return false;
  }
  return true;
}

bool TurntableStatus::all_homed() const noexcept {
  for (const auto& a : axes) {
    if (!a.homed) return false;
  }
  return true;
}

bool TurntableStatus::any_moving() const noexcept {
  for (const auto& a : axes) {
    if (a.moving) return true;
  }
  return false;
}

void check_move(const std::array<AxisLimits, 3>& limits, const Attitude& target,
                const Rates& rates) {
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisLimits& l = limits[i];
    std::ostringstream msg;
    if (!std::isfinite(target[i])) {
      msg << kAxisNames[i] << " target is not a number";
      throw LimitError(msg.str());
    }
    if (!l.allows(target[i])) {
      msg << kAxisNames[i] << " = " << target[i] << " deg is outside the limits [" << l.min_deg
          << ", " << l.max_deg << "] deg";
      throw LimitError(msg.str());
    }
    if (rates[i] && !(*rates[i] > 0.0 && *rates[i] <= l.max_rate_deg_s)) {
      msg << kAxisNames[i] << " rate " << *rates[i] << " deg/s is outside (0, " << l.max_rate_deg_s
          << "] deg/s";
      throw LimitError(msg.str());
    }
  }
}

namespace {

template <typename Done>
TurntableStatus wait_for(Turntable& turntable, Clock::duration timeout, Clock::duration poll,
                         const char* what, Done done) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    TurntableStatus s;
    try {
      s = turntable.status();
    } catch (...) {
      turntable.stop();
      throw;
    }
    if (s.estop || s.fault) {
      turntable.stop();
      throw DeviceFault("turntable", what,
                        s.estop ? DeviceFault::Kind::kEmergencyStop : DeviceFault::Kind::kFault,
                        s.fault_code);
    }
    if (done(s)) return s;
    if (Clock::now() >= deadline) {
      turntable.stop();
      throw DeviceError("turntable", what, std::nullopt, "timed out");
    }
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace

TurntableStatus wait_in_position(Turntable& turntable, Clock::duration timeout,
                                 Clock::duration poll) {
  return wait_for(turntable, timeout, poll, "wait_in_position",
                  [](const TurntableStatus& s) { return s.all_in_position(); });
}

TurntableStatus wait_homed(Turntable& turntable, Clock::duration timeout, Clock::duration poll) {
  return wait_for(turntable, timeout, poll, "wait_homed",
                  [](const TurntableStatus& s) { return s.all_homed() && !s.any_moving(); });
}

}  // namespace rig::drivers
