// The frame the cartesian charts draw in (private to plot/): plot area, y axis with grid lines,
// category labels, legend.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/sphere_map.h"
#include "rig/plot/svg.h"

namespace rig::plot::detail {

inline bool finite_point(const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The extent of a chart's finite points (scatter and line charts); empty when there is none.
struct Extent {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  void add(const Point& p) {
    if (!finite_point(p)) return;
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
    y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
  }
  bool empty() const { return x_lo > x_hi; }
};
template <typename Series>
Extent extent_of(const std::vector<Series>& series) {
  Extent e;
  for (const auto& s : series)
    for (const auto& p : s.points) e.add(p);
  return e;
}

// A series' class: its own, else default_series_class(index).
template <typename Chart>
std::string series_class(const Chart& chart, std::size_t s) {
  const std::string& given = chart.series[s].css_class;
  return given.empty() ? default_series_class(s) : given;
}

Rect plot_area(double width, double height, const ChartMargins& margins);

// Grid lines and tick labels of a vertical axis at area.x, the axis title turned along it.
void draw_y_axis(Svg& svg, const Rect& area, const Ticks& ticks, const LinearScale& y,
                 std::string_view title);
// The same for a horizontal axis along the area's bottom.
void draw_x_axis(Svg& svg, const Rect& area, const Ticks& ticks, const LinearScale& x,
                 std::string_view title);
// One label under each category's centre; every k-th only when they would overlap.
void draw_categories(Svg& svg, const Rect& area, const std::vector<std::string>& categories,
                     const LinearScale& x, std::string_view title);
// A dashed line at y = 0 when 0 lies inside the axis' domain.
void draw_zero_line(Svg& svg, const Rect& area, const LinearScale& y);

// A scatter point of `marker`'s shape, centred on `at`, of about the area of a circle of
// radius `r` (the squares and triangles do not look larger or smaller than the circles).
void draw_marker(Svg& svg, Marker marker, Point at, double r, const std::string& css_class,
                 const std::string& tooltip = {});

struct LegendEntry {
  std::string name;
  std::string css_class;
  // A scatter series' swatch has its points' shape (issue 26: the legend showed circles for
  // squares and triangles); none is a bar chart's square.
  std::optional<Marker> marker{};
};
// In one row above the area, right-aligned.
void draw_legend(Svg& svg, const Rect& area, const std::vector<LegendEntry>& entries);

// The ticks and scale of a value axis over [lo, hi] (0 included when `with_zero`), the domain
// widened to the outer ticks so that the axis ends on a labelled line.
struct ValueAxis {
  Ticks ticks;
  LinearScale scale;
};
ValueAxis value_axis(double lo, double hi, bool with_zero, double range_from, double range_to,
                     int target_count);

// The sphere map's two discs with their titles, graticule and rim labels (sphere_map.cpp), for
// the map of points and the map of densities alike.
void draw_sphere_discs(Svg& svg, const SphereMapLayout& layout);

}  // namespace rig::plot::detail
