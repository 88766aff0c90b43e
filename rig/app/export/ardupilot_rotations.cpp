#include "export/ardupilot_rotations.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace rig::app::internal {

namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double deg) { return deg * kPi / 180.0; }

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

solver::Mat3 ArdupilotRotation::matrix() const {
  const Eigen::AngleAxisd roll(radians(roll_deg), solver::Vec3::UnitX());
  const Eigen::AngleAxisd pitch(radians(pitch_deg), solver::Vec3::UnitY());
  const Eigen::AngleAxisd yaw(radians(yaw_deg), solver::Vec3::UnitZ());
  solver::Mat3 q = (yaw * pitch * roll).toRotationMatrix();
  // Right angles exactly: cos(pi/2) is 6e-17, not 0.
  for (int i = 0; i < 9; ++i)
    if (std::abs(q.data()[i]) < 1e-15) q.data()[i] = 0;
  return q;
}

const std::vector<ArdupilotRotation>& ardupilot_rotations() {
  static const std::vector<ArdupilotRotation> table = {
      {"NONE", 0, 0, 0, 0},
      {"YAW_45", 1, 0, 0, 45},
      {"YAW_90", 2, 0, 0, 90},
      {"YAW_135", 3, 0, 0, 135},
      {"YAW_180", 4, 0, 0, 180},
      {"YAW_225", 5, 0, 0, 225},
      {"YAW_270", 6, 0, 0, 270},
      {"YAW_315", 7, 0, 0, 315},
      {"ROLL_180", 8, 180, 0, 0},
      {"ROLL_180_YAW_45", 9, 180, 0, 45},
      {"ROLL_180_YAW_90", 10, 180, 0, 90},
      {"ROLL_180_YAW_135", 11, 180, 0, 135},
      {"PITCH_180", 12, 0, 180, 0},
      {"ROLL_180_YAW_225", 13, 180, 0, 225},
      {"ROLL_180_YAW_270", 14, 180, 0, 270},
      {"ROLL_180_YAW_315", 15, 180, 0, 315},
      {"ROLL_90", 16, 90, 0, 0},
      {"ROLL_90_YAW_45", 17, 90, 0, 45},
      {"ROLL_90_YAW_90", 18, 90, 0, 90},
      {"ROLL_90_YAW_135", 19, 90, 0, 135},
      {"ROLL_270", 20, 270, 0, 0},
      {"ROLL_270_YAW_45", 21, 270, 0, 45},
      {"ROLL_270_YAW_90", 22, 270, 0, 90},
      {"ROLL_270_YAW_135", 23, 270, 0, 135},
      {"PITCH_90", 24, 0, 90, 0},
      {"PITCH_270", 25, 0, 270, 0},
      {"PITCH_180_YAW_90", 26, 0, 180, 90},
      {"PITCH_180_YAW_270", 27, 0, 180, 270},
      {"ROLL_90_PITCH_90", 28, 90, 90, 0},
      {"ROLL_180_PITCH_90", 29, 180, 90, 0},
      {"ROLL_270_PITCH_90", 30, 270, 90, 0},
      {"ROLL_90_PITCH_180", 31, 90, 180, 0},
      {"ROLL_270_PITCH_180", 32, 270, 180, 0},
      {"ROLL_90_PITCH_270", 33, 90, 270, 0},
      {"ROLL_180_PITCH_270", 34, 180, 270, 0},
      {"ROLL_270_PITCH_270", 35, 270, 270, 0},
      {"ROLL_90_PITCH_180_YAW_90", 36, 90, 180, 90},
      {"ROLL_90_YAW_270", 37, 90, 0, 270},
      {"ROLL_90_PITCH_68_YAW_293", 38, 90, 68.8, 293.3},
      {"PITCH_315", 39, 0, 315, 0},
      {"ROLL_90_PITCH_315", 40, 90, 315, 0},
      {"PITCH_7", 41, 0, 7, 0},
      {"ROLL_45", 42, 45, 0, 0},
      {"ROLL_315", 43, 315, 0, 0},
  };
  return table;
}

std::optional<ArdupilotRotation> ardupilot_rotation(std::string_view name) {
  std::string key = upper(name);
  if (key.rfind("ROTATION_", 0) == 0) key.erase(0, 9);
  int number = -1;
  const auto [end, error] = std::from_chars(key.data(), key.data() + key.size(), number);
  const bool numeric = error == std::errc() && end == key.data() + key.size();
  for (const auto& r : ardupilot_rotations())
    if (numeric ? r.number == number : r.name == key) return r;
  return std::nullopt;
}

double angle_between_deg(const solver::Mat3& a, const solver::Mat3& b) {
  const Eigen::AngleAxisd d(a.transpose() * b);
  return d.angle() * 180.0 / kPi;
}

NearestRotation nearest_ardupilot_rotation(const solver::Mat3& rotation) {
  NearestRotation best{ardupilot_rotations().front(), 1e300};
  for (const auto& r : ardupilot_rotations()) {
    const double angle = angle_between_deg(r.matrix(), rotation);
    if (angle < best.angle_deg - 1e-9) best = {r, angle};
  }
  return best;
}

}  // namespace rig::app::internal
