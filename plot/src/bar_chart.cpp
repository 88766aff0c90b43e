#include "rig/plot/bar_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "chart_frame.h"

namespace rig::plot {

using detail::series_class;

namespace {

std::string value_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

}  // namespace

BarLayout layout_bar_chart(const BarChart& chart) {
  BarLayout layout;
  layout.area = detail::plot_area(chart.width, chart.height, chart.margins);
  const Rect& area = layout.area;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& s : chart.series)
    for (const auto& v : s.values)
      if (v && std::isfinite(*v)) lo = std::min(lo, *v), hi = std::max(hi, *v);
  if (lo > hi) lo = hi = 0;
  const auto axis = detail::value_axis(lo, hi, true, area.bottom(), area.y, chart.target_ticks);
  layout.ticks = axis.ticks;
  layout.y = axis.scale;

  const std::size_t n = std::max<std::size_t>(1, chart.categories.size());
  const double band = area.width / static_cast<double>(n);
  layout.x = LinearScale(-0.5, static_cast<double>(n) - 0.5, area.x, area.right());
  const std::size_t series = std::max<std::size_t>(1, chart.series.size());
  const double bar_width = band * (1 - 2 * kBarGroupGap) / static_cast<double>(series);
  const double zero = layout.y(0);
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const auto& values = chart.series[s].values;
    for (std::size_t c = 0; c < std::min(values.size(), chart.categories.size()); ++c) {
      if (!values[c] || !std::isfinite(*values[c])) continue;
      const double v = *values[c];
      const double top = layout.y(std::max(v, 0.0));
      const double x = area.x + static_cast<double>(c) * band + band * kBarGroupGap +
                       static_cast<double>(s) * bar_width;
      layout.bars.push_back({c, s, v, {x, top, bar_width, std::abs(layout.y(v) - zero)}});
    }
  }
  return layout;
}

std::string render_bar_chart(const BarChart& chart) {
  const BarLayout layout = layout_bar_chart(chart);
  Svg svg(chart.width, chart.height, chart.label, "chart bar-chart");
  detail::draw_y_axis(svg, layout.area, layout.ticks, layout.y, chart.y_label);
  detail::draw_categories(svg, layout.area, chart.categories, layout.x, chart.x_label);
  std::vector<detail::LegendEntry> legend;
  for (std::size_t s = 0; s < chart.series.size(); ++s)
    legend.push_back({chart.series[s].name, series_class(chart, s), std::nullopt});
  detail::draw_legend(svg, layout.area, legend);
  svg.begin_group("bars");
  for (const auto& bar : layout.bars) {
    const std::string tip = chart.series[bar.series].name + ", " + chart.categories[bar.category] +
                            ": " + value_text(bar.value) +
                            (chart.unit.empty() ? "" : " " + chart.unit);
    svg.rect(bar.rect, series_class(chart, bar.series), tip);
  }
  svg.end_group();
  detail::draw_zero_line(svg, layout.area, layout.y);
  if (layout.bars.empty())
    svg.text({layout.area.x + layout.area.width / 2, layout.area.y + layout.area.height / 2},
             "no values", Anchor::kMiddle, "empty-note");
  return svg.str();
}

}  // namespace rig::plot
