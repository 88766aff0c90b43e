// The turntable by hand: after an e-stop or a fault (`rig stop`, `rig home`, `rig reset`) and
// jogging it (`rig move`). Each connects, acts, and returns the status it leaves the table in.
// The waits stop the table and return early when `stop` is requested (a signal).
#pragma once

#include <chrono>
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <optional>
#include <string>

#include "rig/drivers/devices.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/run_engine.h"

namespace rig::app {

// Commands every axis to stop.
drivers::TurntableStatus stop_turntable(const drivers::RigProfile& profile);

// Clears a latched fault and enables the drives; a pressed e-stop stays a DeviceFault.
drivers::TurntableStatus reset_turntable(const drivers::RigProfile& profile);

// What a manual action tells as it goes ("homing", "moving to ...").
using ActionNote = std::function<void(const std::string&)>;

// Enables when needed, homes every axis and waits (the timeout on the rig's clock). Throws
// drivers::DeviceFault on a fault or e-stop, drivers::DeviceError on timeout; nullopt when
// `stop` was requested (the table is stopped by then).
std::optional<drivers::TurntableStatus> home_turntable(const drivers::RigProfile& profile,
                                                       std::chrono::milliseconds timeout,
                                                       const procedures::StopRequest& stop,
                                                       const ActionNote& note = {});

// Moves to `target` (refused with drivers::LimitError before connecting when it breaks the
// profile's limits), homing first when needed, and waits until the move is done: in position
// and on target (drivers::MoveCheck). nullopt when `stop` was requested.
std::optional<drivers::TurntableStatus> move_turntable(const drivers::RigProfile& profile,
                                                       const drivers::Attitude& target,
                                                       const drivers::Rates& rates,
                                                       std::chrono::milliseconds timeout,
                                                       const procedures::StopRequest& stop,
                                                       const ActionNote& note = {});

nlohmann::json turntable_status_json(const drivers::TurntableStatus& status);

}  // namespace rig::app
