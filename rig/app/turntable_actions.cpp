#include "rig/app/turntable_actions.h"

#include <nlohmann/json.hpp>

#include "rig/drivers/modbus_devices.h"

namespace rig::app {

drivers::TurntableStatus stop_turntable(const drivers::RigProfile& profile) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  turntable->stop();
  return turntable->status();
}

drivers::TurntableStatus reset_turntable(const drivers::RigProfile& profile) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  turntable->reset_fault();
  turntable->enable();
  return turntable->status();
}

drivers::TurntableStatus home_turntable(const drivers::RigProfile& profile,
                                        std::chrono::milliseconds timeout) {
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  const drivers::TurntableStatus before = turntable->status();
  if (!before.enabled && !before.fault && !before.estop) turntable->enable();
  turntable->home();
  return drivers::wait_homed(*turntable,
                             std::chrono::duration_cast<drivers::Clock::duration>(timeout));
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
