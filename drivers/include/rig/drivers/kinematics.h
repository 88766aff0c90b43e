// The one place where an attitude becomes a rotation (DESIGN.md, "Conventions").
//
// An attitude (phi, gamma, theta) holds the commanded angles of the turntable's outer, middle
// and inner axes, in degrees. Each axis turns the sensor about one of the sensor's axes (x, y
// or z, in the sensor frame at the zero attitude) with a sign. The inner axis rides on the
// middle gimbal, which rides on the outer one, so the rotation taking sensor-frame vectors to
// the table (lab) frame is
//     R = R_outer(s_o phi) * R_middle(s_m gamma) * R_inner(s_i theta)
// with R_a(angle) the right-handed rotation about axis a. A field B given in the table frame is
// seen by an ideal sensor as R^T B.
//
// Default chain (what a profile without [kinematics] gets): outer +z (heading), middle +x,
// inner +y. With it, phi = 90 turns a field along table +x into sensor -y.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace rig::drivers {

struct Attitude {
  double phi_deg = 0.0;    // outer axis
  double gamma_deg = 0.0;  // middle axis
  double theta_deg = 0.0;  // inner axis

  double operator[](std::size_t axis) const noexcept {
    return axis == 0 ? phi_deg : axis == 1 ? gamma_deg : theta_deg;
  }
  double& operator[](std::size_t axis) noexcept {
    return axis == 0 ? phi_deg : axis == 1 ? gamma_deg : theta_deg;
  }
};

enum class SensorAxis { kX, kY, kZ };

struct ChainLink {
  SensorAxis axis = SensorAxis::kZ;
  int sign = 1;  // +1 or -1
};

struct KinematicChain {
  std::array<ChainLink, 3> links{ChainLink{SensorAxis::kZ, 1}, ChainLink{SensorAxis::kX, 1},
                                 ChainLink{SensorAxis::kY, 1}};  // outer, middle, inner
};

inline constexpr std::array<const char*, 3> kAxisNames{"phi", "gamma", "theta"};

// Sensor frame -> table frame, as documented above.
Eigen::Matrix3d attitude_rotation(const KinematicChain& chain, const Attitude& attitude);

// "+z", "-x", "y" -> link; nullopt when malformed.
std::optional<ChainLink> parse_chain_link(std::string_view text) noexcept;
std::string to_string(const ChainLink& link);

}  // namespace rig::drivers
