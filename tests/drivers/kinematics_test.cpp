#include "rig/drivers/kinematics.h"

#include <gtest/gtest.h>

namespace rig::drivers {
namespace {

TEST(Kinematics, ZeroAttitudeIsIdentity) {
  EXPECT_TRUE(attitude_rotation({}, {}).isApprox(Eigen::Matrix3d::Identity()));
}

TEST(Kinematics, DefaultOuterAxisIsHeadingAboutZ) {
  // Documented: phi = 90 turns a table-frame field along +x into sensor -y.
  const Eigen::Matrix3d r = attitude_rotation({}, {90.0, 0.0, 0.0});
  const Eigen::Vector3d seen = r.transpose() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(seen.isApprox(-Eigen::Vector3d::UnitY(), 1e-12)) << seen.transpose();
}

TEST(Kinematics, InnerAxisRidesOnTheOuterOne) {
  // Outer +z by 90 then inner +y by 90: the sensor's y axis (inner axis) now lies along
  // table -x, and the sensor x axis (turned about y onto -z) points down.
  const Eigen::Matrix3d r = attitude_rotation({}, {90.0, 0.0, 90.0});
  EXPECT_TRUE((r * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((r * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(Kinematics, SignReversesTheRotation) {
  KinematicChain chain;
  chain.links[0] = {SensorAxis::kZ, -1};
  EXPECT_TRUE(
      attitude_rotation(chain, {30.0, 0, 0}).isApprox(attitude_rotation({}, {-30.0, 0, 0}), 1e-12));
}

TEST(Kinematics, ParsesLinks) {
  EXPECT_EQ(parse_chain_link("-x")->sign, -1);
  EXPECT_EQ(parse_chain_link("y")->axis, SensorAxis::kY);
  EXPECT_FALSE(parse_chain_link("+w"));
  EXPECT_EQ(to_string(ChainLink{SensorAxis::kZ, -1}), "-z");
}

}  // namespace
}  // namespace rig::drivers
