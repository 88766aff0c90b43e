// ArduPilot's named sensor rotations (libraries/AP_Math/rotations.h, enum Rotation), as
// COMPASS_ORIENTn and AHRS_ORIENTATION take them. Private to rig/app.
//
// Each is the rotation ArduPilot's Vector3::rotate() applies (libraries/AP_Math/vector3.cpp):
// Q = Rz(yaw) Ry(pitch) Rx(roll) with the angles of its name, as AP_Math's test_rotations
// checks against Matrix3::from_euler(); ROLL_90_PITCH_68_YAW_293 is roll 90, pitch 68.8,
// yaw 293.3 (rotations.h says so). ArduPilot applies it to the raw field before the
// calibration (AP_Compass_Backend::rotate_field, then correct_field).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/reading.h"

namespace rig::app::internal {

struct ArdupilotRotation {
  std::string_view name;  // without ROTATION_: "NONE", "YAW_90", "ROLL_180", ...
  int number;             // the parameter's value
  double roll_deg, pitch_deg, yaw_deg;

  solver::Mat3 matrix() const;
};

// Every rotation an orientation parameter takes (0 .. 43), in the enum's order.
const std::vector<ArdupilotRotation>& ardupilot_rotations();

// By name ("YAW_90", "ROTATION_YAW_90" or "yaw_90") or number ("2"); nullopt when unknown.
std::optional<ArdupilotRotation> ardupilot_rotation(std::string_view name);

// The named rotation nearest to `rotation` and the angle between them, in degrees.
struct NearestRotation {
  ArdupilotRotation rotation;
  double angle_deg = 0;
};
NearestRotation nearest_ardupilot_rotation(const solver::Mat3& rotation);

// The angle of the rotation that takes `a` to `b`, in degrees.
double angle_between_deg(const solver::Mat3& a, const solver::Mat3& b);

}  // namespace rig::app::internal
