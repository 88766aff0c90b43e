// The simulator's parts without sockets: motion, the magnetic model, the truth file, faults.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "../../drivers/src/sim/axis_motion.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/simulator.h"

namespace rig::drivers {
namespace {

TEST(AxisMotion, TrapezoidReachesTheTargetInTheExpectedTime) {
  sim::AxisMotion axis(0.0);
  axis.start(90.0, 30.0, 60.0, 0.0);  // 0.5 s up, 2.5 s cruise, 0.5 s down
  EXPECT_NEAR(axis.duration(), 3.5, 1e-12);
  EXPECT_NEAR(axis.position(0.5), 7.5, 1e-12);
  EXPECT_NEAR(axis.position(1.75), 45.0, 1e-12);
  EXPECT_NEAR(axis.position(3.0), 82.5, 1e-12);
  EXPECT_TRUE(axis.moving(3.4));
  EXPECT_FALSE(axis.moving(3.5));
  EXPECT_EQ(axis.position(10.0), 90.0);
}

TEST(AxisMotion, ShortMovesAreTrianglesAndHaltFreezes) {
  sim::AxisMotion axis(10.0);
  axis.start(9.0, 30.0, 60.0, 1.0);  // 1 deg back: never reaches 30 deg/s
  EXPECT_NEAR(axis.duration(), 2.0 * std::sqrt(1.0 / 60.0), 1e-12);
  EXPECT_LT(axis.position(1.1), 10.0);
  axis.halt(1.1);
  const double here = axis.position(1.1);
  EXPECT_EQ(axis.position(5.0), here);
  EXPECT_FALSE(axis.moving(1.1));
}

TEST(MagneticTruth, DefaultsAreNearThePapersLab) {
  const MagneticTruth t = default_truth();
  EXPECT_NEAR(t.lab_field_nt.norm(), 46700.0, 100.0);
  // Non-orthogonality rows are unit vectors (direction cosines, eq. 4).
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(t.non_orthogonality.row(i).norm(), 1.0, 1e-12);
}

TEST(MagneticTruth, IdealSensorWithoutCarrierSeesTheRotatedField) {
  MagneticTruth t;
  t.offset_nt.setZero();
  t.scale.setOnes();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(t.expected_field(r, false).isApprox(r.transpose() * t.lab_field_nt, 1e-12));
}

TEST(MagneticTruth, CarrierFollowsEquationFifteen) {
  MagneticTruth t = default_truth();
  t.offset_nt.setZero();
  t.scale.setOnes();
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d f0 = t.expected_field(r, false);  // = C F
  const Eigen::Vector3d fm = t.expected_field(r, true);
  // Fm - Fc = K (C F + Fc)
  EXPECT_TRUE((fm - t.hard_iron_nt).isApprox(t.soft_iron * (f0 + t.hard_iron_nt), 1e-12));
}

TEST(MagneticTruth, DipoleOnTheAxisDoublesAlongAndHalvesAcross) {
  // On the dipole axis (u = z) the field is 2 m / (4 pi r^3) along z, -1 m / (4 pi r^3) across.
  const Eigen::Matrix3d k =
      soft_iron_from_dipole({0.0, 0.0, 0.5}, 0.003, Eigen::Vector3d::Constant(10.0));
  const double c = 0.003 / (4.0 * M_PI * 0.125) * 10.0;
  EXPECT_NEAR(k(2, 2), 1.0 + 2.0 * c, 1e-12);
  EXPECT_NEAR(k(0, 0), 1.0 - c, 1e-12);
  EXPECT_NEAR(k(0, 2), 0.0, 1e-12);
}

TEST(MagneticTruth, ParsesAFileAndRefusesUnknownKeys) {
  const MagneticTruth t = parse_truth(
      "[field]\nlab = [1000.0, 0, 0]\n[sensor]\nnoise = 0\nnon_orthogonality_deg = [1, 0, 0]\n"
      "[carrier]\nhard_iron = [1, 2, 3]\n[carrier.dipole]\nposition = [0, 0, 0.3]\n"
      "volume = 0.003\nsusceptibility = [5, 5, 5]\n",
      "truth.toml");
  EXPECT_EQ(t.lab_field_nt.x(), 1000.0);
  EXPECT_EQ(t.noise_nt, 0.0);
  EXPECT_NEAR(t.non_orthogonality(1, 0), std::sin(M_PI / 180.0), 1e-12);
  EXPECT_GT(t.soft_iron(2, 2), 1.0);
  try {
    parse_truth("[sensor]\nnoise = 1\nnoize = 2\n", "truth.toml");
    FAIL();
  } catch (const ProfileError& e) {
    EXPECT_EQ(std::string(e.what()), "truth.toml:3: unknown key 'sensor.noize'; did you mean 'sensor.noise'?");
  }
}

// Issue 11: a truth file's syntax errors in plain words, at line and column.
TEST(MagneticTruth, SyntaxErrorsAreInPlainWords) {
  const auto what_of = [](const std::string& text) -> std::string {
    try {
      parse_truth(text, "truth.toml");
    } catch (const ProfileError& e) {
      return e.what();
    }
    return "parsed";
  };
  EXPECT_EQ(what_of("[sensor\nnoise = 1\n"),
            "truth.toml:1:8: expected ']' to close the table header");
  EXPECT_EQ(what_of("[sensor]\nnoise = low\n"),
            "truth.toml:2:9: 'low' is not a value: text needs quotes (\"low\"); numbers, true and "
            "false do not");
  EXPECT_EQ(what_of("[sensor]\nnoise = 1\nnoise = 2\n"),
            "truth.toml:3:9: duplicate key 'noise': it is already set above");
  EXPECT_EQ(what_of("[field]\nlab = [1, 2, 3\n"),
            "truth.toml:2:16: the array is not closed: its ']' is missing");
  EXPECT_EQ(what_of("[field]\nlab = [1, 2, 3\n[sensor]\n"),
            "truth.toml:3:1: expected ',' or ']' in the array, found '[' (is its closing ']' "
            "missing?)");
}

TEST(FaultSpec, ParsesEveryKind) {
  const FaultSpec d = parse_fault("delay=300ms@5x2");
  EXPECT_EQ(d.kind, FaultSpec::Kind::kDelay);
  EXPECT_EQ(d.delay.count(), 300);
  EXPECT_EQ(d.after_requests, 5u);
  EXPECT_EQ(d.count, 2u);
  EXPECT_EQ(parse_fault("drop").after_requests, 0u);
  EXPECT_EQ(parse_fault("exception@4x2").count, 2u);
  EXPECT_EQ(parse_fault("close@20").kind, FaultSpec::Kind::kClose);
  EXPECT_EQ(*parse_fault("fault@2.5s").after_seconds, 2.5);
  EXPECT_EQ(parse_fault("estop@40").after_requests, 40u);
  EXPECT_THROW(parse_fault("melt@3"), ProfileError);
  EXPECT_THROW(parse_fault("drop@3s"), ProfileError);
  EXPECT_THROW(parse_fault("delay=abc"), ProfileError);
}

TEST(FaultSpec, ParsesTheDeviceFaultsWithTheirAxisOrNoise) {
  const FaultSpec stuck = parse_fault("stuck=gamma@30");
  EXPECT_EQ(stuck.kind, FaultSpec::Kind::kStuck);
  EXPECT_EQ(stuck.axis, 1u);
  EXPECT_EQ(stuck.after_requests, 30u);
  const FaultSpec short_move = parse_fault("short@1.5s");
  EXPECT_EQ(short_move.kind, FaultSpec::Kind::kShort);
  EXPECT_EQ(short_move.axis, 0u);  // phi by default
  EXPECT_EQ(*short_move.after_seconds, 1.5);
  EXPECT_EQ(parse_fault("short=theta").axis, 2u);
  EXPECT_EQ(parse_fault("noise=3000nT@4").noise_nt, 3000.0);
  EXPECT_THROW(parse_fault("stuck=psi"), ProfileError);
  EXPECT_THROW(parse_fault("noise=-1"), ProfileError);
  EXPECT_THROW(parse_fault("drop=phi"), ProfileError);
}

}  // namespace
}  // namespace rig::drivers
