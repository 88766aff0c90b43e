// A line chart: series of points joined in order over a numeric x axis, a non-finite y
// breaking the line (a gap is drawn as a gap, never bridged), and shaded bands behind them
// (e.g. the intervals a run's steps were sampling in). The caller bounds the points: one path
// per series, one <rect> per band.
#pragma once

#include <string>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/svg.h"

namespace rig::plot {

struct LineSeries {
  std::string name;
  std::string css_class;      // empty: default_series_class(index)
  std::vector<Point> points;  // in x order; a point with a non-finite y ends a stretch
};

struct LineBand {
  double from_x = 0;
  double to_x = 0;
  std::string css_class;
  std::string tooltip;
};

struct LineChart {
  std::string label;
  std::vector<LineSeries> series;
  std::vector<LineBand> bands;
  std::string x_label;
  std::string y_label;
  double width = 720;
  double height = 240;
  ChartMargins margins;
  int target_ticks = 6;
};

struct LineLayout {
  Rect area;
  Ticks x_ticks;
  Ticks y_ticks;
  LinearScale x;
  LinearScale y;
  // Per series, its stretches of consecutive finite points, in SVG coordinates.
  std::vector<std::vector<std::vector<Point>>> stretches;
  std::vector<Rect> bands;  // in the order of LineChart::bands
};

// Geometry only: the x axis spans every finite point and band, the y axis every finite y and 0.
LineLayout layout_line_chart(const LineChart& chart);

// The <svg>: one <path> per series (a move at each stretch), a <circle> for a stretch of one
// point, one <rect> per band.
std::string render_line_chart(const LineChart& chart);

}  // namespace rig::plot
