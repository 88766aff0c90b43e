#include "rig/plot/scatter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chart_frame.h"

namespace rig::plot {

using detail::finite_point;
using detail::series_class;

ScatterLayout layout_scatter(const ScatterChart& chart) {
  ScatterLayout layout;
  layout.area = detail::plot_area(chart.width, chart.height, chart.margins);
  const Rect& area = layout.area;
  const detail::Extent e = detail::extent_of(chart.series);
  double x_lo = e.x_lo, x_hi = e.x_hi, y_lo = e.y_lo, y_hi = e.y_hi;
  if (x_lo > x_hi) x_lo = x_hi = y_lo = y_hi = 0;
  const auto y_axis = detail::value_axis(y_lo, y_hi, chart.y_includes_zero, area.bottom(), area.y,
                                         chart.target_ticks);
  layout.y_ticks = y_axis.ticks;
  layout.y = y_axis.scale;
  if (chart.x_categories.empty()) {
    const auto x_axis =
        detail::value_axis(x_lo, x_hi, false, area.x, area.right(), chart.target_ticks);
    layout.x_ticks = x_axis.ticks;
    layout.x = x_axis.scale;
  } else {
    layout.x = LinearScale(-0.5, static_cast<double>(chart.x_categories.size()) - 0.5, area.x,
                           area.right());
  }
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const auto& points = chart.series[s].points;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (finite_point(points[i]))
        layout.marks.push_back({s, i, {layout.x(points[i].x), layout.y(points[i].y)}});
  }
  return layout;
}

std::string render_scatter(const ScatterChart& chart) {
  const ScatterLayout layout = layout_scatter(chart);
  Svg svg(chart.width, chart.height, chart.label, "chart scatter");
  detail::draw_y_axis(svg, layout.area, layout.y_ticks, layout.y, chart.y_label);
  if (chart.x_categories.empty())
    detail::draw_x_axis(svg, layout.area, layout.x_ticks, layout.x, chart.x_label);
  else
    detail::draw_categories(svg, layout.area, chart.x_categories, layout.x, chart.x_label);
  if (chart.y_includes_zero) detail::draw_zero_line(svg, layout.area, layout.y);
  std::vector<detail::LegendEntry> legend;
  for (std::size_t s = 0; s < chart.series.size(); ++s)
    legend.push_back({chart.series[s].name, series_class(chart, s), chart.series[s].marker});
  detail::draw_legend(svg, layout.area, legend);
  svg.begin_group("marks");
  for (const auto& m : layout.marks) {
    const auto& series = chart.series[m.series];
    const std::string tip = m.index < series.tooltips.size() ? series.tooltips[m.index] : "";
    detail::draw_marker(svg, series.marker, m.at, chart.marker_radius,
                        series_class(chart, m.series) + " mark", tip);
  }
  svg.end_group();
  if (layout.marks.empty())
    svg.text({layout.area.x + layout.area.width / 2, layout.area.y + layout.area.height / 2},
             "no values", Anchor::kMiddle, "empty-note");
  return svg.str();
}

}  // namespace rig::plot
