// frame_alignment(): the rotation closest to A, its angle and axis.
#include <gtest/gtest.h>

#include <cmath>

#include "attitude_simulation.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using testing::axis_rotation;

const Vec3 kAxis = Vec3(1, 2, 3).normalized();

TEST(FrameAlignment, RecoversAKnownRotation) {
  const Mat3 Q = axis_rotation(30.0, kAxis);
  const FrameAlignment frame = frame_alignment(Q);
  EXPECT_LT((frame.rotation - Q).norm(), 1e-12);
  EXPECT_NEAR(frame.angle_deg, 30.0, 1e-10);
  EXPECT_LT((frame.axis - kAxis).norm(), 1e-12);
}

TEST(FrameAlignment, IgnoresAUniformScaleAndASymmetricStretch) {
  const Mat3 Q = axis_rotation(1.5, kAxis);
  const FrameAlignment scaled = frame_alignment(1.01 * Q);
  EXPECT_LT((scaled.rotation - Q).norm(), 1e-12);
  EXPECT_NEAR(scaled.angle_deg, 1.5, 1e-10);
  EXPECT_LT((scaled.axis - kAxis).norm(), 1e-10);
  // Scale factors on the sensor's axes (S diagonal, positive): A = S Q, still Q.
  const FrameAlignment stretched = frame_alignment(Vec3(1.002, 0.998, 1.001).asDiagonal() * Q);
  EXPECT_LT((stretched.rotation - Q).norm(), 1e-12);
  EXPECT_NEAR(stretched.angle_deg, 1.5, 1e-9);
}

TEST(FrameAlignment, TakesTheClosestRotationWhenAContainsAReflection) {
  // A channel wired backwards: det A < 0. Q diag(1.05, 1.02, 0.9) diag(1, 1, -1): the closest
  // rotation flips the direction of the smallest singular value back, leaving Q.
  const Mat3 Q = axis_rotation(40.0, kAxis);
  const Mat3 A = Q * Vec3(1.05, 1.02, -0.9).asDiagonal();
  ASSERT_LT(A.determinant(), 0);
  const FrameAlignment frame = frame_alignment(A);
  EXPECT_NEAR(frame.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((frame.rotation - Q).norm(), 1e-12);
  EXPECT_NEAR(frame.angle_deg, 40.0, 1e-10);
}

TEST(FrameAlignment, GivesNoAngleAndTheZAxisForNoRotation) {
  const FrameAlignment frame = frame_alignment(Vec3(1.01, 0.99, 1.0).asDiagonal());
  EXPECT_LT((frame.rotation - Mat3::Identity()).norm(), 1e-15);
  EXPECT_EQ(frame.angle_deg, 0.0);
  EXPECT_EQ(frame.axis, Vec3::UnitZ());
}

TEST(FrameAlignment, KeepsItsPrecisionForTinyAngles) {
  const FrameAlignment frame = frame_alignment(axis_rotation(1e-6, kAxis));
  EXPECT_NEAR(frame.angle_deg, 1e-6, 1e-12);
  EXPECT_LT((frame.axis - kAxis).norm(), 1e-6);
}

TEST(FrameAlignment, FindsTheAxisNearAndAt180Degrees) {
  for (const double angle : {135.0, 179.9999, 180.0}) {
    const FrameAlignment frame = frame_alignment(axis_rotation(angle, kAxis));
    EXPECT_NEAR(frame.angle_deg, angle, 1e-9) << angle;
    EXPECT_NEAR(frame.axis.norm(), 1.0, 1e-12) << angle;
    // At exactly 180 degrees the axis and its opposite are the same rotation.
    const double expected =
        angle == 180.0 ? std::abs(frame.axis.dot(kAxis)) : frame.axis.dot(kAxis);
    EXPECT_NEAR(expected, 1.0, 1e-12) << angle;
  }
}

TEST(FrameAlignment, RefusesANonFiniteMatrix) {
  Mat3 A = Mat3::Identity();
  A(1, 2) = std::nan("");
  EXPECT_THROW(frame_alignment(A), std::invalid_argument);
}

}  // namespace
}  // namespace rig::solver
