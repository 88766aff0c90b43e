// Grouped bar charts: one group per category, one bar per series, bars grow up from 0 for
// positive values and down for negative ones.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/svg.h"

namespace rig::plot {

struct BarSeries {
  std::string name;
  std::string css_class;                      // empty: default_series_class(index)
  std::vector<std::optional<double>> values;  // one per category; empty: no bar there
};

struct BarChart {
  std::string label;  // the figure's accessible name and <title>
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  std::string x_label;
  std::string y_label;
  std::string unit;  // in the bars' tooltips, e.g. "nT"
  double width = 720;
  double height = 260;
  ChartMargins margins;
  int target_ticks = 5;
};

// Each category owns an equal band of the plot area; its group of bars leaves kBarGroupGap of
// the band free on either side and splits the rest evenly among the series.
inline constexpr double kBarGroupGap = 0.1;

struct BarMark {
  std::size_t category = 0;
  std::size_t series = 0;
  double value = 0;
  Rect rect;
};

struct BarLayout {
  Rect area;
  Ticks ticks;
  LinearScale y;  // value -> SVG y
  LinearScale x;  // category index -> the band's centre
  std::vector<BarMark> bars;
};

// Geometry only: the y axis spans the values and 0, widened to nice ticks. Non-finite values
// are left out like missing ones.
BarLayout layout_bar_chart(const BarChart& chart);

// The <svg>: grid, axes, category labels, legend, one <rect> per bar (with a tooltip
// "series, category: value unit"), or a note when there is no value at all.
std::string render_bar_chart(const BarChart& chart);

}  // namespace rig::plot
