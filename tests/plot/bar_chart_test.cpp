#include "rig/plot/bar_chart.h"

#include <gtest/gtest.h>

namespace rig::plot {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// 460 x 250 with margins 50/10/20/30: the plot area is x 50..450, y 20..220. Two categories of
// 200 each; the group leaves 10% (20) free on either side, so two series get 80 each. Values
// -50..100 give ticks of 50 from -50 to 100: 200 px for 150 units, 4/3 px per unit, 0 at
// y = 220 - 50 * 4/3 = 153.33.
BarChart two_by_two() {
  BarChart chart;
  chart.label = "test";
  chart.categories = {"t1", "t2"};
  chart.series = {{"before", "", {100.0, -50.0}}, {"after", "after", {50.0, std::nullopt}}};
  chart.width = 460;
  chart.height = 250;
  chart.margins = {50, 10, 20, 30};
  chart.unit = "nT";
  return chart;
}

TEST(BarChart, PlacesAPositiveBarOnZeroAndUpToItsValue) {
  const BarLayout layout = layout_bar_chart(two_by_two());
  EXPECT_DOUBLE_EQ(layout.area.x, 50);
  EXPECT_DOUBLE_EQ(layout.area.width, 400);
  EXPECT_EQ(layout.ticks.values, (std::vector<double>{-50, 0, 50, 100}));
  ASSERT_EQ(layout.bars.size(), 3u);    // the missing value has no bar
  const Rect& r = layout.bars[0].rect;  // before, t1: 100
  EXPECT_DOUBLE_EQ(r.x, 70);
  EXPECT_DOUBLE_EQ(r.width, 80);
  EXPECT_DOUBLE_EQ(r.y, 20);
  EXPECT_NEAR(r.height, 100 * 4.0 / 3, 1e-9);
  const Rect& after = layout.bars[2].rect;  // after, t1: 50, beside the first bar
  EXPECT_EQ(layout.bars[2].series, 1u);
  EXPECT_DOUBLE_EQ(after.x, 150);
  EXPECT_NEAR(after.y, 220 - 100 * 4.0 / 3, 1e-9);
  EXPECT_NEAR(after.bottom(), 220 - 50 * 4.0 / 3, 1e-9);
}

TEST(BarChart, HangsANegativeBarDownFromZero) {
  const BarLayout layout = layout_bar_chart(two_by_two());
  const BarMark& bar = layout.bars[1];  // before, t2: -50
  EXPECT_EQ(bar.category, 1u);
  EXPECT_DOUBLE_EQ(bar.rect.x, 270);
  EXPECT_NEAR(bar.rect.y, 220 - 50 * 4.0 / 3, 1e-9);
  EXPECT_NEAR(bar.rect.bottom(), 220, 1e-9);
}

TEST(BarChart, RendersOneRectPerBarWithItsValueAsTooltip) {
  const std::string svg = render_bar_chart(two_by_two());
  EXPECT_EQ(count(svg, "<rect class=\"after\""), 2);  // one bar and its legend swatch
  EXPECT_NE(svg.find("<title>before, t2: -50.0 nT</title>"), std::string::npos) << svg;
  EXPECT_NE(svg.find(">\xE2\x88\x92"
                     "50</text>"),
            std::string::npos);  // the lowest tick
  EXPECT_NE(svg.find("class=\"zero\""), std::string::npos);
}

TEST(BarChart, EscapesCategoriesAndSeriesNames) {
  BarChart chart = two_by_two();
  chart.categories[0] = "<script>alert(1)</script>";
  chart.series[0].name = "\"><img src=x onerror=alert(1)>";
  const std::string svg = render_bar_chart(chart);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("<img"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
}

TEST(BarChart, SaysSoWhenThereIsNothingToDraw) {
  BarChart chart;
  chart.categories = {"a"};
  chart.series = {{"s", "", {std::nullopt}}};
  EXPECT_TRUE(layout_bar_chart(chart).bars.empty());
  EXPECT_NE(render_bar_chart(chart).find("no values"), std::string::npos);
}

}  // namespace
}  // namespace rig::plot
