// Issue 26, findings 5 and 7: the figures of a run read the same on every front end.
#include "rig/app/common/display_text.h"

#include <gtest/gtest.h>

namespace rig::app {
namespace {

drivers::AxisLimits continuous() {
  drivers::AxisLimits l;
  l.continuous = true;
  return l;
}

TEST(AngleText, AContinuousAxisReadsInZeroTo360) {
  EXPECT_EQ(angle_text(1368.0, continuous()), "288.00");  // the wound-up heading of a run
  EXPECT_EQ(angle_text(-90.0, continuous()), "270.00");   // a commanded 270 the short way
  EXPECT_EQ(angle_text(360.0, continuous()), "0.00");
  EXPECT_EQ(angle_text(359.999, continuous()), "0.00");  // rounded first: never 360.00
  EXPECT_EQ(angle_text(-0.001, continuous()), "0.00");   // never -0.00
  EXPECT_EQ(angle_text(-720.0, continuous(), 1), "0.0");
}

TEST(AngleText, ALimitedAxisReadsAsItIsButNeverAsMinusZero) {
  const drivers::AxisLimits limited;
  EXPECT_EQ(angle_text(-90.0, limited), "-90.00");
  EXPECT_EQ(angle_text(-0.001, limited), "0.00");
  EXPECT_EQ(angle_text(-0.04, limited, 1), "0.0");
  EXPECT_EQ(angle_text(45.125, limited, 1), "45.1");
}

TEST(AttitudeText, EachAxisByItsLimits) {
  const std::array<drivers::AxisLimits, 3> limits{continuous(), drivers::AxisLimits{},
                                                  drivers::AxisLimits{}};
  EXPECT_EQ(attitude_text({1368.0, -0.001, -45.0}, limits), "(288.00, 0.00, -45.00)");
}

TEST(DurationText, MinutesAndSecondsAsTheConsolePrintsThem) {
  EXPECT_EQ(duration_text(132.4), "2m12s");
  EXPECT_EQ(duration_text(5), "0m05s");
  EXPECT_EQ(duration_text(-3), "0m00s");
  EXPECT_EQ(duration_text(3725), "1h02m");
}

}  // namespace
}  // namespace rig::app
