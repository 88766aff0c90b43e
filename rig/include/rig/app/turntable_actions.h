// The turntable after an e-stop or a fault (`rig stop`, `rig home`, `rig reset`): each connects,
// acts, and returns the status it leaves the table in.
#pragma once

#include <chrono>
#include <nlohmann/json_fwd.hpp>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"

namespace rig::app {

// Commands every axis to stop.
drivers::TurntableStatus stop_turntable(const drivers::RigProfile& profile);

// Clears a latched fault and enables the drives; a pressed e-stop stays a DeviceFault.
drivers::TurntableStatus reset_turntable(const drivers::RigProfile& profile);

// Enables when needed, homes every axis and waits (the timeout on the rig's clock). Throws
// drivers::DeviceFault on a fault or e-stop, drivers::DeviceError on timeout.
drivers::TurntableStatus home_turntable(const drivers::RigProfile& profile,
                                        std::chrono::milliseconds timeout);

nlohmann::json turntable_status_json(const drivers::TurntableStatus& status);

}  // namespace rig::app
