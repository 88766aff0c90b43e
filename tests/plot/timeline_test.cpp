#include "rig/plot/timeline.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rig::plot {
namespace {

// 520 wide, margins 100/20/30/40: area x 100..500. Times up to 38 s with about 8 ticks: steps of
// 5 s (38 / 8 = 4.75) from 0 to 40, so 10 px per second. Rows of 20: two rows and the marks'.
TimelineChart chart() {
  TimelineChart c;
  c.label = "run";
  c.rows = {"reference", "carrier"};
  c.spans = {{1, 10, 20, "", "t1"}, {0, 5, 5.01, "", "short"}, {0, 1, std::nan(""), "", ""}};
  c.marks_row = "events";
  c.marks = {{38, "", "done"}};
  c.width = 520;
  c.row_height = 20;
  c.margins = {100, 20, 30, 40};
  return c;
}

TEST(Timeline, PlacesASpanInItsRowFromStartToEnd) {
  const TimelineLayout layout = layout_timeline(chart());
  EXPECT_DOUBLE_EQ(layout.height, 30 + 3 * 20 + 40);
  EXPECT_DOUBLE_EQ(layout.ticks.step, 5);
  EXPECT_DOUBLE_EQ(layout.ticks.values.back(), 40);
  const Rect& r = layout.spans[0];
  EXPECT_DOUBLE_EQ(r.x, 200);
  EXPECT_DOUBLE_EQ(r.width, 100);
  EXPECT_DOUBLE_EQ(r.y + r.height / 2, 30 + 1.5 * 20);  // centred in the second row
}

TEST(Timeline, KeepsAShortSpanVisibleAndLeavesAnUnfinishedOneOut) {
  const TimelineLayout layout = layout_timeline(chart());
  EXPECT_DOUBLE_EQ(layout.spans[1].width, kMinSpanWidth);
  EXPECT_NEAR(layout.spans[1].x + kMinSpanWidth / 2, 150.05, 1e-9);
  EXPECT_DOUBLE_EQ(layout.spans[2].width, 0);
  const std::string svg = render_timeline(chart());
  EXPECT_EQ(svg.find("<title></title>"), std::string::npos);
}

TEST(Timeline, PutsMarksInTheirOwnRowBelow) {
  const TimelineLayout layout = layout_timeline(chart());
  ASSERT_EQ(layout.marks.size(), 1u);
  EXPECT_DOUBLE_EQ(layout.marks[0].x, 480);
  EXPECT_DOUBLE_EQ(layout.marks[0].y, 30 + 2.5 * 20);
  EXPECT_NE(render_timeline(chart()).find("<title>done</title></circle>"), std::string::npos);
}

}  // namespace
}  // namespace rig::plot
