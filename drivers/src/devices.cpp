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

double angle_error(const AxisLimits& limits, double measured_deg, double target_deg) noexcept {
  const double error = measured_deg - target_deg;
  return limits.continuous ? std::remainder(error, 360.0) : error;
}

MoveCheck::MoveCheck(const std::array<AxisLimits, 3>& limits, StatusTiming timing,
                     const Attitude& target)
    : limits_(limits), timing_(timing), target_(target) {}

std::string MoveCheck::miss(const TurntableStatus& status) const {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  for (std::size_t i = 0; i < 3; ++i) {
    const double measured = status.axes[i].position_deg;
    const double error = angle_error(limits_[i], measured, target_[i]);
    if (std::abs(error) <= limits_[i].in_position_deg) continue;
    if (out.tellp() > 0) out << "; ";
    out << kAxisNames[i] << " at " << measured << " deg, " << error << " deg from " << target_[i]
        << " (window " << limits_[i].in_position_deg << ")";
  }
  return out.str();
}

std::string MoveCheck::pending(const TurntableStatus& status) const {
  std::string moving;
  for (std::size_t i = 0; i < 3; ++i) {
    if (status.axes[i].moving) moving += (moving.empty() ? "" : ", ") + std::string(kAxisNames[i]);
  }
  if (!moving.empty()) return moving + " still moving";
  const std::string off = miss(status);
  if (!status.all_in_position()) return "not in position" + (off.empty() ? "" : ": " + off);
  return off;
}

bool MoveCheck::done(const TurntableStatus& status, Clock::time_point now) {
  if (!status.all_in_position() || status.any_moving()) {
    off_target_since_.reset();
    return false;
  }
  const std::string off = miss(status);
  if (off.empty()) return true;
  // A status read just after the command may still show the table at rest where it was.
  if (!off_target_since_) off_target_since_ = now;
  if (now - *off_target_since_ > timing_.confirm_timeout) {
    throw DeviceError("turntable", "move_to", std::nullopt, "stopped off target: " + off);
  }
  return false;
}

namespace {

// Every way out but success commands a stop first (DESIGN.md: on any exit path the turntable
// is commanded to stop); stop()'s own result is not the caller's error, so it is not reported.
template <typename Done, typename Pending>
TurntableStatus wait_for(Turntable& turntable, Clock::duration timeout, Clock::duration poll,
                         const std::function<void()>& on_poll, const char* what, Done done,
                         Pending pending) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    TurntableStatus s;
    try {
      if (on_poll) on_poll();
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
    try {
      if (done(s)) return s;
    } catch (const DeviceError&) {
      turntable.stop();
      throw;
    }
    if (Clock::now() >= deadline) {
      turntable.stop();
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count();
      throw DeviceError("turntable", what, std::nullopt,
                        "timed out after " + std::to_string(ms) + " ms: " + pending(s));
    }
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace

TurntableStatus wait_in_position(Turntable& turntable, const Attitude& target,
                                 Clock::duration timeout, Clock::duration poll,
                                 const std::function<void()>& on_poll) {
  MoveCheck check(turntable.limits(), turntable.timing(), target);
  return wait_for(
      turntable, timeout, poll, on_poll, "wait_in_position",
      [&](const TurntableStatus& s) { return check.done(s, Clock::now()); },
      [&](const TurntableStatus& s) { return check.pending(s); });
}

TurntableStatus wait_homed(Turntable& turntable, Clock::duration timeout, Clock::duration poll,
                           const std::function<void()>& on_poll) {
  return wait_for(
      turntable, timeout, poll, on_poll, "wait_homed",
      [](const TurntableStatus& s) { return s.all_homed() && !s.any_moving(); },
      [](const TurntableStatus& s) { return s.any_moving() ? "still moving" : "not homed"; });
}

}  // namespace rig::drivers
