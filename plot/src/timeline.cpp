#include "rig/plot/timeline.h"

#include <algorithm>
#include <cmath>

#include "chart_frame.h"

namespace rig::plot {

namespace {

std::size_t row_count(const TimelineChart& chart) {
  return chart.rows.size() + (chart.marks.empty() ? 0 : 1);
}

}  // namespace

TimelineLayout layout_timeline(const TimelineChart& chart) {
  TimelineLayout layout;
  const auto rows = static_cast<double>(std::max<std::size_t>(1, row_count(chart)));
  layout.height = chart.margins.top + rows * chart.row_height + chart.margins.bottom;
  layout.area = detail::plot_area(chart.width, layout.height, chart.margins);
  double hi = 0;
  for (const auto& s : chart.spans)
    if (std::isfinite(s.start_s) && std::isfinite(s.end_s)) hi = std::max({hi, s.start_s, s.end_s});
  for (const auto& m : chart.marks)
    if (std::isfinite(m.t_s)) hi = std::max(hi, m.t_s);
  const auto axis =
      detail::value_axis(0, hi, true, layout.area.x, layout.area.right(), chart.target_ticks);
  layout.ticks = axis.ticks;
  layout.x = axis.scale;
  const double bar = chart.row_height * 0.64;
  for (const auto& s : chart.spans) {
    if (!std::isfinite(s.start_s) || !std::isfinite(s.end_s) || s.row >= chart.rows.size()) {
      layout.spans.push_back({});
      continue;
    }
    double x0 = layout.x(std::min(s.start_s, s.end_s));
    double x1 = layout.x(std::max(s.start_s, s.end_s));
    if (x1 - x0 < kMinSpanWidth) {
      const double mid = 0.5 * (x0 + x1);
      x0 = mid - kMinSpanWidth / 2;
      x1 = mid + kMinSpanWidth / 2;
    }
    const double row_top = layout.area.y + static_cast<double>(s.row) * chart.row_height;
    layout.spans.push_back({x0, row_top + (chart.row_height - bar) / 2, x1 - x0, bar});
  }
  const double marks_y =
      layout.area.y + (static_cast<double>(chart.rows.size()) + 0.5) * chart.row_height;
  for (const auto& m : chart.marks)
    layout.marks.push_back({std::isfinite(m.t_s) ? layout.x(m.t_s) : layout.area.x, marks_y});
  return layout;
}

std::string render_timeline(const TimelineChart& chart) {
  const TimelineLayout layout = layout_timeline(chart);
  Svg svg(chart.width, layout.height, chart.label, "chart timeline");
  detail::draw_x_axis(svg, layout.area, layout.ticks, layout.x, chart.x_label);
  std::vector<std::string> titles = chart.rows;
  if (!chart.marks.empty()) titles.push_back(chart.marks_row);
  for (std::size_t r = 0; r < titles.size(); ++r) {
    const double y = layout.area.y + (static_cast<double>(r) + 0.5) * chart.row_height;
    svg.text({layout.area.x - 6, y + 3.5}, titles[r], Anchor::kEnd, "category-label");
    svg.line({layout.area.x, layout.area.y + static_cast<double>(r + 1) * chart.row_height},
             {layout.area.right(), layout.area.y + static_cast<double>(r + 1) * chart.row_height},
             "grid");
  }
  svg.line({layout.area.x, layout.area.y}, {layout.area.x, layout.area.bottom()}, "axis");
  svg.begin_group("spans");
  for (std::size_t i = 0; i < chart.spans.size(); ++i) {
    if (layout.spans[i].width <= 0) continue;
    const auto& s = chart.spans[i];
    svg.rect(layout.spans[i], s.css_class.empty() ? default_series_class(s.row) : s.css_class,
             s.tooltip);
  }
  svg.end_group();
  svg.begin_group("marks");
  for (std::size_t i = 0; i < chart.marks.size(); ++i) {
    const auto& m = chart.marks[i];
    svg.circle(layout.marks[i], 3.5, m.css_class.empty() ? "series-0 mark" : m.css_class + " mark",
               m.tooltip);
  }
  svg.end_group();
  return svg.str();
}

}  // namespace rig::plot
