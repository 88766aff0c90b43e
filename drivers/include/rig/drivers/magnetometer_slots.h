// The magnetometers of a rig that carries several at once (issue 29): each slot of the profile
// (`[[magnetometer]]`) is one sensor, with its own driver, register map, unit id and mounting.
// A run of a batch makes one magnetometer driver per slot from slot_profile().
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "rig/drivers/profile.h"

namespace rig::drivers {

// The name a profile's one `[magnetometer]` goes by.
inline constexpr std::string_view kSingleSlotName = "sensor";

// Where the slot's name is used (the command line's slot=SERIAL, messages): letters, digits,
// '_' and '-', 1 to 32 of them. Empty when `name` is one; else why not.
std::string slot_name_problem(std::string_view name);

// The unit id the slot's registers are read under: its own, else its connection's. A serial
// line instrument has none (-1).
int slot_unit_id(const RigProfile& profile, std::size_t slot);

// The connection the slot's magnetometer is reached over: its own, else the profile's.
Connection slot_connection(const RigProfile& profile, std::size_t slot);
bool slot_has_own_connection(const RigProfile& profile, std::size_t slot);

// The profile as one sensor's run sees it: `magnetometer` is that slot's.
RigProfile slot_profile(const RigProfile& profile, std::size_t slot);

std::optional<std::size_t> find_slot(const RigProfile& profile, std::string_view name);

// R = Rz(yaw) Ry(pitch) Rx(roll), degrees: sensor frame -> table frame.
Eigen::Matrix3d mounting_rotation(double yaw_deg, double pitch_deg, double roll_deg);

}  // namespace rig::drivers
