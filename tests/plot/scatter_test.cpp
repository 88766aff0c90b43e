#include "rig/plot/scatter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rig::plot {
namespace {

// 460 x 250, margins 50/10/20/30: area x 50..450, y 20..220. Four categories over [-0.5, 3.5]:
// 100 px each, category i at x = 100 + 100 i. y from -1 to 3 (ticks of 1): 50 px per unit.
ScatterChart chart() {
  ScatterChart c;
  c.label = "residuals";
  c.x_categories = {"a", "b", "c", "d"};
  c.series = {{"x", "", Marker::kCircle, {{0, -1}, {2, 0}}, {"a: -1", "c: 0"}},
              {"y", "", Marker::kSquare, {{1, 3}}, {}},
              {"z", "", Marker::kTriangle, {{3, 1}, {3, std::nan("")}}, {}}};
  c.width = 460;
  c.height = 250;
  c.margins = {50, 10, 20, 30};
  return c;
}

TEST(Scatter, PutsCategoricalPointsOnTheirCategorysCentre) {
  const ScatterLayout layout = layout_scatter(chart());
  EXPECT_EQ(layout.y_ticks.values, (std::vector<double>{-1, 0, 1, 2, 3}));
  ASSERT_EQ(layout.marks.size(), 4u);  // the NaN point is left out
  EXPECT_DOUBLE_EQ(layout.marks[0].at.x, 100);
  EXPECT_DOUBLE_EQ(layout.marks[0].at.y, 220);
  EXPECT_DOUBLE_EQ(layout.marks[1].at.x, 300);
  EXPECT_DOUBLE_EQ(layout.marks[1].at.y, 170);
  EXPECT_DOUBLE_EQ(layout.marks[2].at.y, 20);
  EXPECT_DOUBLE_EQ(layout.marks[3].at.x, 400);
}

TEST(Scatter, NumericAxesGetNiceTicksOnBothSides) {
  ScatterChart c;
  c.series = {{"s", "", Marker::kCircle, {{0, 0}, {100, 10}}, {}}};
  c.width = 460;
  c.height = 250;
  c.margins = {50, 10, 20, 30};
  const ScatterLayout layout = layout_scatter(c);
  EXPECT_EQ(layout.x_ticks.values, (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_DOUBLE_EQ(layout.marks[1].at.x, 450);
  EXPECT_DOUBLE_EQ(layout.marks[1].at.y, 20);
}

TEST(Scatter, DrawsCirclesSquaresAndTrianglesWithTheirTooltips) {
  const std::string svg = render_scatter(chart());
  EXPECT_NE(svg.find("<circle class=\"series-0 mark\" cx=\"100\" cy=\"220\" r=\"3.5\">"
                     "<title>a: -1</title></circle>"),
            std::string::npos)
      << svg;
  EXPECT_NE(svg.find("<rect class=\"series-1 mark\""), std::string::npos);
  EXPECT_NE(svg.find("<path class=\"series-2 mark\" d=\"M400 "), std::string::npos);
}

// The legend's swatch of each series has its points' shape (issue 26: three circles for
// circles, squares and triangles). The swatches carry the series' class without "mark".
TEST(Scatter, LegendShowsEachSeriesWithItsMarkersShape) {
  const std::string svg = render_scatter(chart());
  EXPECT_NE(svg.find("<circle class=\"series-0\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<rect class=\"series-1\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<path class=\"series-2\""), std::string::npos) << svg;
  EXPECT_EQ(svg.find("<circle class=\"series-1\""), std::string::npos) << svg;
  EXPECT_EQ(svg.find("<circle class=\"series-2\""), std::string::npos) << svg;
}

}  // namespace
}  // namespace rig::plot
