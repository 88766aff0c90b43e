#include "rig/plot/density.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rig::plot {
namespace {

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(DensityGrid, CountsEachPointInItsCellAndTheUpperBoundInTheLast) {
  DensityGrid g(0, 10, -1, 1, 10, 2);
  g.add({0, -1});  // first column, lower row
  g.add({9.99, 0.5});
  g.add({10, 1});     // the upper bounds belong to the last cell
  g.add({10.01, 0});  // outside: not counted
  g.add({std::nan(""), 0});
  EXPECT_EQ(g.count(0, 0), 1u);
  EXPECT_EQ(g.count(9, 1), 2u);
  EXPECT_EQ(g.total(), 3u);
  EXPECT_EQ(g.max_count(), 2u);
}

TEST(DensityGrid, WidensARangeOfZeroWidth) {
  DensityGrid g(5, 5, 0, 0, 4, 4);
  g.add({5, 0});
  EXPECT_EQ(g.total(), 1u);
  EXPECT_LT(g.x_lo(), 5);
  EXPECT_GT(g.x_hi(), 5);
}

TEST(DensityClass, ShadesOnALogarithmicScaleFromOneToTheLargestCount) {
  EXPECT_EQ(density_class(0, 1000), "");
  EXPECT_EQ(density_class(1, 1000), "density-1");
  EXPECT_EQ(density_class(3, 1000), "density-1");  // 1000^(1/5) = 3.98
  EXPECT_EQ(density_class(4, 1000), "density-2");
  EXPECT_EQ(density_class(1000, 1000), "density-5");
  EXPECT_EQ(density_class(1, 1), "density-5");
}

// A million points draw as at most one rect per run of a shade in a row, whatever their
// number; the highlights as circles, named in the legend.
TEST(RenderDensity, DrawsAMillionPointsInBoundedMarksAndNamesTheHighlights) {
  DensityChart chart;
  chart.label = "errors";
  chart.grid = DensityGrid(0, 1e6, -100, 100, 120, 40);
  for (int i = 0; i < 1000000; ++i)
    chart.grid.add({static_cast<double>(i), 100 * std::sin(i * 0.001)});
  chart.highlights_title = "worst:";
  chart.highlights = {{"r<1>: 99.9 nT", {5, 99.9}, "r<1>"}, {"r2: -99 nT", {7, -99}, ""}};
  const std::string svg = render_density(chart);
  EXPECT_LE(occurrences(svg, "class=\"density-"), 120 * 40 + 5);
  EXPECT_GT(occurrences(svg, "class=\"density-"), 40);
  EXPECT_EQ(occurrences(svg, "class=\"highlight mark\""), 2);
  EXPECT_NE(svg.find(">r&lt;1&gt;: 99.9 nT<"), std::string::npos) << "named in the legend";
  EXPECT_LT(svg.size(), 400000u);
}

TEST(RenderSphereDensity, ShadesCellsOfBothDiscs) {
  SphereDensity map(20);
  map.label = "coverage";
  for (int i = 0; i < 5000; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 5000, r = std::sqrt(1 - z * z), phi = i * 2.39996;
    map.add({r * std::cos(phi), r * std::sin(phi), z});
  }
  map.highlights = {{"worst", {0, 0, 1}, "worst: 12 nT"}};
  EXPECT_EQ(map.grid(Hemisphere::kUpper).total() + map.grid(Hemisphere::kLower).total(), 5000u);
  const std::string svg = render_sphere_density(map);
  EXPECT_GT(occurrences(svg, "class=\"density-"), 20);
  EXPECT_EQ(occurrences(svg, "class=\"highlight mark\""), 1);
  EXPECT_EQ(occurrences(svg, "class=\"disc\""), 2);
}

}  // namespace
}  // namespace rig::plot
