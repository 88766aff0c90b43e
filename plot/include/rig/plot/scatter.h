// Scatter plots: points of several series on a numeric or a categorical x axis.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/svg.h"

namespace rig::plot {

struct ScatterSeries {
  std::string name;
  std::string css_class;  // empty: default_series_class(index)
  Marker marker = Marker::kCircle;
  std::vector<Point> points;          // data coordinates
  std::vector<std::string> tooltips;  // one per point, or none
};

struct ScatterChart {
  std::string label;
  std::vector<ScatterSeries> series;
  // When not empty, the x axis is categorical: category i sits at x = i and the axis spans
  // [-0.5, n - 0.5] (points may be offset within their category's band to keep series apart).
  std::vector<std::string> x_categories;
  std::string x_label;
  std::string y_label;
  bool y_includes_zero = true;  // and a dashed line at 0
  double marker_radius = 3.5;
  double width = 720;
  double height = 260;
  ChartMargins margins;
  int target_ticks = 5;
};

struct ScatterMark {
  std::size_t series = 0;
  std::size_t index = 0;  // of the point in its series
  Point at;               // SVG coordinates
};

struct ScatterLayout {
  Rect area;
  Ticks x_ticks;  // empty values on a categorical axis
  Ticks y_ticks;
  LinearScale x;
  LinearScale y;
  std::vector<ScatterMark> marks;
};

// Geometry only; non-finite points are left out.
ScatterLayout layout_scatter(const ScatterChart& chart);

// The <svg>: markers are <circle>, <rect> (square) and <path> (triangle) elements.
std::string render_scatter(const ScatterChart& chart);

}  // namespace rig::plot
