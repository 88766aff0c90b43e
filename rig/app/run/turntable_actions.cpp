#include "rig/app/run/turntable_actions.h"

#include <functional>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "rig/app/common/display_text.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/heartbeat.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::app {

namespace {

// A stop the table did not confirm is never a quiet return.
void stop_or_warn(drivers::Turntable& t, const std::string& why) {
  if (!t.stop()) throw procedures::StopUnconfirmed(why);
}

}  // namespace

drivers::TurntableStatus stop_turntable(const drivers::RigProfile& profile) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  stop_or_warn(*turntable, "rig stop");
  return turntable->status();
}

drivers::TurntableStatus reset_turntable(const drivers::RigProfile& profile) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  turntable->reset_fault();
  turntable->enable();
  return turntable->status();
}

namespace {

// Polls until done(status); stops the turntable on fault, timeout, a stop request, or a move
// that ended off target (done() throws).
template <typename Done>
std::optional<drivers::TurntableStatus> wait(drivers::Turntable& t,
                                             std::chrono::milliseconds timeout, const char* what,
                                             const procedures::StopRequest& stop, Done done) {
  const auto deadline = drivers::Clock::now() + timeout;
  for (;;) {
    if (stop.stop_requested()) {
      stop_or_warn(t, stop.reason());
      return std::nullopt;
    }
    const drivers::TurntableStatus s = t.status();
    if (s.fault || s.estop) {
      stop_or_warn(t, std::string(what) + ": the turntable faulted");
      throw drivers::DeviceFault(
          "turntable", what,
          s.estop ? drivers::DeviceFault::Kind::kEmergencyStop : drivers::DeviceFault::Kind::kFault,
          s.fault_code);
    }
    try {
      if (done(s)) return s;
    } catch (const drivers::DeviceError& e) {
      stop_or_warn(t, e.what());
      throw;
    }
    if (drivers::Clock::now() > deadline) {
      stop_or_warn(t, std::string(what) + " timed out");
      const auto m = s.measured();
      std::ostringstream text;
      text << std::fixed << std::setprecision(3) << "timed out; measured phi " << m.phi_deg
           << "  gamma " << m.gamma_deg << "  theta " << m.theta_deg << " deg";
      throw drivers::DeviceError("turntable", what, std::nullopt, text.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void tell(const ActionNote& note, const std::string& message) {
  if (note) note(message);
}

// Homing can take a while (a continuous axis unwinding): the axes' angles once a second,
// so that it never looks hung (issue 26).
std::function<bool(const drivers::TurntableStatus&)> homed(const drivers::RigProfile& profile,
                                                           const ActionNote& note) {
  auto last = std::make_shared<drivers::Clock::time_point>(drivers::Clock::now());
  return [&profile, note, last](const drivers::TurntableStatus& st) {
    if (st.all_homed() && !st.any_moving()) return true;
    if (note && drivers::Clock::now() - *last >= std::chrono::seconds(1)) {
      *last = drivers::Clock::now();
      note("homing: at " + attitude_text(st.measured(), profile.turntable.limits, 1));
    }
    return false;
  };
}

// Enabled and homed, ready to move; false when stopped on the way.
bool ready(drivers::Turntable& turntable, const drivers::RigProfile& profile,
           std::chrono::milliseconds timeout, const procedures::StopRequest& stop,
           const ActionNote& note) {
  const drivers::TurntableStatus s = turntable.status();
  if (!s.enabled && !s.fault && !s.estop) turntable.enable();
  if (s.all_homed()) return true;
  tell(note, "homing");
  turntable.home();
  return wait(turntable, timeout, "home", stop, homed(profile, note)).has_value();
}

}  // namespace

std::optional<drivers::TurntableStatus> home_turntable(const drivers::RigProfile& profile,
                                                       std::chrono::milliseconds timeout,
                                                       const procedures::StopRequest& stop,
                                                       const ActionNote& note) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  drivers::Heartbeat heartbeat(profile);  // the watchdog stops the table if we die meanwhile
  heartbeat.start();
  const drivers::TurntableStatus before = turntable->status();
  if (!before.enabled && !before.fault && !before.estop) turntable->enable();
  tell(note, "homing");
  turntable->home();
  return wait(*turntable, timeout, "home", stop, homed(profile, note));
}

std::optional<drivers::TurntableStatus> move_turntable(const drivers::RigProfile& profile,
                                                       const drivers::Attitude& target,
                                                       const drivers::Rates& rates,
                                                       std::chrono::milliseconds timeout,
                                                       const procedures::StopRequest& stop,
                                                       const ActionNote& note) {
  // Refused before connecting: nothing moves, nothing is written.
  drivers::check_move(profile.turntable.limits, target, rates);
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  drivers::Heartbeat heartbeat(profile);
  heartbeat.start();
  if (!ready(*turntable, profile, timeout, stop, note)) return std::nullopt;
  std::ostringstream where;
  where << "moving to " << target.phi_deg << ", " << target.gamma_deg << ", " << target.theta_deg
        << " deg";
  tell(note, where.str());
  turntable->move_to(target, rates);
  drivers::MoveCheck check(turntable->limits(), turntable->timing(), target);
  return wait(*turntable, timeout, "move_to", stop, [&](const drivers::TurntableStatus& st) {
    return check.done(st, drivers::Clock::now());
  });
}

nlohmann::json turntable_status_json(const drivers::TurntableStatus& status) {
  nlohmann::json axes = nlohmann::json::array();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = status.axes[i];
    axes.push_back({{"axis", drivers::kAxisNames[i]},
                    {"position_deg", a.position_deg},
                    {"moving", a.moving},
                    {"in_position", a.in_position},
                    {"homed", a.homed},
                    {"limit", a.limit}});
  }
  return {{"enabled", status.enabled},
          {"fault", status.fault},
          {"estop", status.estop},
          {"fault_code", status.fault_code},
          {"axes", axes}};
}

}  // namespace rig::app
