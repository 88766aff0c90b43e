#include "rig/plot/line_chart.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chart_frame.h"

namespace rig::plot {

using detail::finite_point;

LineLayout layout_line_chart(const LineChart& chart) {
  LineLayout layout;
  layout.area = detail::plot_area(chart.width, chart.height, chart.margins);
  const Rect& area = layout.area;
  const detail::Extent e = detail::extent_of(chart.series);
  double x_lo = e.x_lo, x_hi = e.x_hi, y_lo = e.y_lo, y_hi = e.y_hi;
  for (const auto& b : chart.bands) {
    if (!std::isfinite(b.from_x) || !std::isfinite(b.to_x)) continue;
    x_lo = std::min({x_lo, b.from_x, b.to_x}), x_hi = std::max({x_hi, b.from_x, b.to_x});
  }
  if (x_lo > x_hi) x_lo = x_hi = 0;
  if (y_lo > y_hi) y_lo = y_hi = 0;
  const auto y_axis =
      detail::value_axis(y_lo, y_hi, true, area.bottom(), area.y, chart.target_ticks);
  layout.y_ticks = y_axis.ticks;
  layout.y = y_axis.scale;
  const auto x_axis =
      detail::value_axis(x_lo, x_hi, false, area.x, area.right(), chart.target_ticks);
  layout.x_ticks = x_axis.ticks;
  layout.x = x_axis.scale;
  for (const auto& s : chart.series) {
    auto& stretches = layout.stretches.emplace_back();
    bool open = false;
    for (const auto& p : s.points) {
      if (!finite_point(p)) {
        open = false;
        continue;
      }
      if (!open) stretches.emplace_back();
      open = true;
      stretches.back().push_back({layout.x(p.x), layout.y(p.y)});
    }
  }
  for (const auto& b : chart.bands) {
    if (!std::isfinite(b.from_x) || !std::isfinite(b.to_x)) {
      layout.bands.push_back({});
      continue;
    }
    const double x0 = layout.x(std::min(b.from_x, b.to_x));
    const double x1 = layout.x(std::max(b.from_x, b.to_x));
    layout.bands.push_back({x0, area.y, std::max(x1 - x0, 1.0), area.height});
  }
  return layout;
}

std::string render_line_chart(const LineChart& chart) {
  const LineLayout layout = layout_line_chart(chart);
  Svg svg(chart.width, chart.height, chart.label, "chart line-chart");
  svg.begin_group("bands");
  for (std::size_t i = 0; i < chart.bands.size(); ++i)
    if (layout.bands[i].width > 0)
      svg.rect(layout.bands[i], chart.bands[i].css_class, chart.bands[i].tooltip);
  svg.end_group();
  detail::draw_y_axis(svg, layout.area, layout.y_ticks, layout.y, chart.y_label);
  detail::draw_x_axis(svg, layout.area, layout.x_ticks, layout.x, chart.x_label);
  detail::draw_zero_line(svg, layout.area, layout.y);
  std::vector<detail::LegendEntry> legend;
  for (std::size_t s = 0; s < chart.series.size(); ++s)
    legend.push_back({chart.series[s].name, detail::series_class(chart, s)});
  detail::draw_legend(svg, layout.area, legend);
  bool any = false;
  svg.begin_group("lines");
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    PathData d;
    for (const auto& stretch : layout.stretches[s]) {
      any = true;
      if (stretch.size() == 1) {
        svg.circle(stretch.front(), 1.5, detail::series_class(chart, s) + " mark");
        continue;
      }
      d.move_to(stretch.front());
      for (std::size_t i = 1; i < stretch.size(); ++i) d.line_to(stretch[i]);
    }
    if (!d.str().empty())
      svg.path(d.str(), detail::series_class(chart, s) + " line", chart.series[s].name);
  }
  svg.end_group();
  if (!any)
    svg.text({layout.area.x + layout.area.width / 2, layout.area.y + layout.area.height / 2},
             "no values", Anchor::kMiddle, "empty-note");
  return svg.str();
}

}  // namespace rig::plot
