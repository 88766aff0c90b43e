#include "rig/drivers/kinematics.h"

#include <Eigen/Geometry>
#include <numbers>

namespace rig::drivers {

namespace {

Eigen::Vector3d unit(SensorAxis axis) {
  switch (axis) {
    case SensorAxis::kX:
      return Eigen::Vector3d::UnitX();
    case SensorAxis::kY:
      return Eigen::Vector3d::UnitY();
    case SensorAxis::kZ:
      return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

Eigen::Matrix3d attitude_rotation(const KinematicChain& chain, const Attitude& attitude) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < 3; ++i) {
    const ChainLink& link = chain.links[i];
    r = r *
        Eigen::AngleAxisd(link.sign * attitude[i] * kDegToRad, unit(link.axis)).toRotationMatrix();
  }
  return r;
}

std::optional<ChainLink> parse_chain_link(std::string_view text) noexcept {
  ChainLink link;
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    link.sign = text.front() == '-' ? -1 : 1;
    text.remove_prefix(1);
  }
  if (text == "x")
    link.axis = SensorAxis::kX;
  else if (text == "y")
    link.axis = SensorAxis::kY;
  else if (text == "z")
    link.axis = SensorAxis::kZ;
  else
    return std::nullopt;
  return link;
}

std::string to_string(const ChainLink& link) {
  const char* axis = link.axis == SensorAxis::kX ? "x" : link.axis == SensorAxis::kY ? "y" : "z";
  return std::string(link.sign < 0 ? "-" : "+") + axis;
}

}  // namespace rig::drivers
