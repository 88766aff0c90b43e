#include "rig/plot/axis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rig::plot {
namespace {

void expect_ticks(const Ticks& ticks, double step, const std::vector<double>& values) {
  EXPECT_DOUBLE_EQ(ticks.step, step);
  ASSERT_EQ(ticks.values.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_NEAR(ticks.values[i], values[i], 1e-12 * (1 + std::abs(values[i]))) << i;
}

TEST(NiceTicks, ZeroToAHundredInFiveStepsIsEveryTwenty) {
  // (100 - 0) / 5 = 20 = 2 x 10: a nice number already.
  expect_ticks(nice_ticks(0, 100, 5), 20, {0, 20, 40, 60, 80, 100});
}

TEST(NiceTicks, ThePapersBeforeErrorsGetThousandsFromMinusOneThousand) {
  // Table 2's before errors: -258 .. 3430 nT. (3688 / 5 = 737.6 -> 1000.)
  expect_ticks(nice_ticks(-258, 3430, 5), 1000, {-1000, 0, 1000, 2000, 3000, 4000});
}

TEST(NiceTicks, ChoosesTheSmallestOfOneTwoFiveNotBelowTheRawStep) {
  expect_ticks(nice_ticks(0, 1, 5), 0.2, {0, 0.2, 0.4, 0.6, 0.8, 1.0});   // raw 0.2
  expect_ticks(nice_ticks(0, 13, 5), 5, {0, 5, 10, 15});                  // raw 2.6
  expect_ticks(nice_ticks(0, 9, 10), 1, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});  // raw 0.9
  expect_ticks(nice_ticks(-91, 91, 4), 50, {-100, -50, 0, 50, 100});      // raw 45.5
  expect_ticks(nice_ticks(0.003, 0.0071, 4), 0.002, {0.002, 0.004, 0.006, 0.008});
  EXPECT_EQ(nice_ticks(0.003, 0.0071, 4).decimals, 3);
  EXPECT_EQ(nice_ticks(0, 100, 5).decimals, 0);
}

TEST(NiceTicks, TakesTheBoundsInEitherOrderAndWidensAnEmptyRange) {
  expect_ticks(nice_ticks(100, 0, 5), 20, {0, 20, 40, 60, 80, 100});
  expect_ticks(nice_ticks(0, 0, 2), 1, {-1, 0, 1});
  expect_ticks(nice_ticks(5, 5, 4), 0.5, {4, 4.5, 5, 5.5, 6});  // [4, 6]: raw 0.5
  expect_ticks(nice_ticks(std::nan(""), 3, 5), 0.2, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
}

TEST(NiceTicks, LabelsWithTheStepsDecimalsAndATrueMinusSign) {
  const Ticks t = nice_ticks(-1, 1, 4);  // step 0.5
  EXPECT_EQ(tick_label(-0.5, t),
            "\xE2\x88\x92"
            "0.5");
  EXPECT_EQ(tick_label(0, t), "0.0");
  EXPECT_EQ(tick_label(-0.0, t), "0.0");
  EXPECT_EQ(tick_label(1, nice_ticks(0, 100)), "1");
}

TEST(LinearScale, MapsTheDomainOntoADescendingRange) {
  const LinearScale y(-50, 100, 220, 20);  // an SVG y axis: up is smaller
  EXPECT_DOUBLE_EQ(y(-50), 220);
  EXPECT_DOUBLE_EQ(y(100), 20);
  EXPECT_DOUBLE_EQ(y(0), 220 - 50 * 200.0 / 150);
  EXPECT_DOUBLE_EQ(LinearScale(3, 3, 0, 10)(7), 5);
}

}  // namespace
}  // namespace rig::plot
