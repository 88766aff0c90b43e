// The motion model against hand-computed trapezoids and triangles, and continuous-axis wrap.
#include "rig/procedures/motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "procedure_test_util.h"

namespace rig::procedures {
namespace {

drivers::AxisLimits axis(double rate, double acceleration, bool continuous = false) {
  drivers::AxisLimits limits;
  limits.max_rate_deg_s = rate;
  limits.max_acceleration_deg_s2 = acceleration;
  limits.continuous = continuous;
  limits.min_deg = -90;
  limits.max_deg = 90;
  return limits;
}

TEST(Motion, LongMoveIsATrapezoid) {
  // v = 30, a = 60: 0.5 s to reach 30 deg/s over 7.5 deg, and the same to stop; 90 deg leaves
  // 75 deg at 30 deg/s = 2.5 s: 3.5 s in all = d / v + v / a.
  EXPECT_NEAR(axis_move_time_s(90, axis(30, 60)), 3.5, 1e-12);
  EXPECT_NEAR(axis_move_time_s(-90, axis(30, 60)), 3.5, 1e-12);
}

TEST(Motion, ShortMoveIsATriangle) {
  // 5 deg at a = 60 without reaching 30 deg/s: 2.5 deg each half, t_half = sqrt(2 * 2.5 / 60).
  EXPECT_NEAR(axis_move_time_s(5, axis(30, 60)), 2 * std::sqrt(5.0 / 60.0), 1e-12);
  EXPECT_NEAR(axis_move_time_s(5, axis(30, 60)), 0.57735026918962573, 1e-12);
}

TEST(Motion, TrapezoidAndTriangleMeetAtTheThreshold) {
  // d = v^2 / a = 15 deg: the peak is exactly the maximum rate, 1 s either way.
  EXPECT_NEAR(axis_move_time_s(15, axis(30, 60)), 1.0, 1e-12);
  EXPECT_NEAR(axis_move_time_s(15 - 1e-9, axis(30, 60)), 1.0, 1e-9);
}

TEST(Motion, NoMoveTakesNoTime) { EXPECT_EQ(axis_move_time_s(0, axis(30, 60)), 0.0); }

TEST(Motion, AMoveLastsAsLongAsItsSlowestAxis) {
  const AxisLimitsSet limits{axis(30, 60, true), axis(20, 40), axis(20, 40)};
  // phi 90 deg: 3.5 s; gamma 90 deg at v = 20, a = 40: 90 / 20 + 0.5 = 5 s; theta 10 deg:
  // exactly v^2 / a, 1 s.
  EXPECT_NEAR(move_time_s({0, 0, 0}, {90, 90, 10}, limits), 5.0, 1e-12);
  EXPECT_NEAR(move_time_s({0, 0, 0}, {90, 0, 10}, limits), 3.5, 1e-12);
}

TEST(Motion, ContinuousAxisGoesTheShortWayRound) {
  const drivers::AxisLimits heading = axis(30, 60, true);
  EXPECT_DOUBLE_EQ(axis_travel_deg(350, 10, heading), 20);
  EXPECT_DOUBLE_EQ(axis_travel_deg(10, 350, heading), -20);
  EXPECT_DOUBLE_EQ(axis_travel_deg(0, 315, heading), -45);
  EXPECT_DOUBLE_EQ(axis_travel_deg(0, 180, heading), 180);
  EXPECT_DOUBLE_EQ(axis_travel_deg(180, 0, heading), 180);
  EXPECT_DOUBLE_EQ(axis_travel_deg(-720, 30, heading), 30);
  const AxisLimitsSet limits{heading, axis(20, 40), axis(20, 40)};
  // 20 deg of heading: 20 / 30 + 0.5 s.
  EXPECT_NEAR(move_time_s({350, 0, 0}, {10, 0, 0}, limits), 20.0 / 30.0 + 0.5, 1e-12);
}

TEST(Motion, LimitedAxisNeverWraps) {
  const drivers::AxisLimits tilt = axis(20, 40);
  EXPECT_DOUBLE_EQ(axis_travel_deg(-80, 80, tilt), 160);
}

TEST(Motion, CommandedTargetUnwrapsContinuousAxesOnly) {
  const AxisLimitsSet limits{axis(30, 60, true), axis(20, 40), axis(20, 40)};
  const drivers::Attitude next = commanded_target({350, 10, -10}, {10, 20, 30}, limits);
  EXPECT_DOUBLE_EQ(next.phi_deg, 370);
  EXPECT_DOUBLE_EQ(next.gamma_deg, 20);
  EXPECT_DOUBLE_EQ(next.theta_deg, 30);
  EXPECT_DOUBLE_EQ(commanded_target({0, 0, 0}, {315, 0, 0}, limits).phi_deg, -45);
}

TEST(Motion, DefaultProfileLimitsGiveTheDocumentedTimes) {
  const AxisLimitsSet& limits = testing::default_profile().turntable.limits;
  // phi: 30 deg/s, 60 deg/s^2, continuous; gamma, theta: 20 deg/s, 40 deg/s^2.
  EXPECT_NEAR(move_time_s({0, 0, 0}, {180, 0, 0}, limits), 180.0 / 30 + 0.5, 1e-12);
  EXPECT_NEAR(move_time_s({0, 0, 0}, {0, 0, -90}, limits), 90.0 / 20 + 0.5, 1e-12);
}

}  // namespace
}  // namespace rig::procedures
