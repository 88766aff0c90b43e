#include "chart_frame.h"

#include <algorithm>
#include <cmath>

namespace rig::plot {

std::string default_series_class(std::size_t index) {
  return "series-" + std::to_string(index % 6);
}

namespace detail {

namespace {
// Average advance of a character of the 11px sans-serif in plot_css(): enough to keep labels
// apart without measuring text (no font metrics in a pure module).
constexpr double kCharWidth = 6.5;
constexpr double kTickLength = 4;
}  // namespace

void draw_marker(Svg& svg, Marker marker, Point at, double r, const std::string& css_class,
                 const std::string& tooltip) {
  switch (marker) {
    case Marker::kCircle:
      svg.circle(at, r, css_class, tooltip);
      return;
    case Marker::kSquare: {
      const double half = r * 0.886;  // same area as the circle: (2h)^2 = pi r^2
      svg.rect({at.x - half, at.y - half, 2 * half, 2 * half}, css_class, tooltip);
      return;
    }
    case Marker::kTriangle: {
      // Equilateral, centred on its centroid, a little larger than the circle to match.
      const double s = r * 1.35;
      PathData d;
      d.move_to({at.x, at.y - s})
          .line_to({at.x + s * 0.866, at.y + s * 0.5})
          .line_to({at.x - s * 0.866, at.y + s * 0.5})
          .close();
      svg.path(d.str(), css_class, tooltip);
      return;
    }
  }
}

Rect plot_area(double width, double height, const ChartMargins& m) {
  return {m.left, m.top, std::max(1.0, width - m.left - m.right),
          std::max(1.0, height - m.top - m.bottom)};
}

void draw_y_axis(Svg& svg, const Rect& area, const Ticks& ticks, const LinearScale& y,
                 std::string_view title) {
  for (const double v : ticks.values) {
    const double py = y(v);
    svg.line({area.x, py}, {area.right(), py}, "grid");
    svg.line({area.x - kTickLength, py}, {area.x, py}, "axis");
    svg.text({area.x - kTickLength - 2, py + 3.5}, tick_label(v, ticks), Anchor::kEnd,
             "tick-label");
  }
  svg.line({area.x, area.y}, {area.x, area.bottom()}, "axis");
  if (!title.empty())
    svg.text({14, area.y + area.height / 2}, title, Anchor::kMiddle, "axis-label", -90);
}

void draw_x_axis(Svg& svg, const Rect& area, const Ticks& ticks, const LinearScale& x,
                 std::string_view title) {
  for (const double v : ticks.values) {
    const double px = x(v);
    svg.line({px, area.y}, {px, area.bottom()}, "grid");
    svg.line({px, area.bottom()}, {px, area.bottom() + kTickLength}, "axis");
    svg.text({px, area.bottom() + 16}, tick_label(v, ticks), Anchor::kMiddle, "tick-label");
  }
  svg.line({area.x, area.bottom()}, {area.right(), area.bottom()}, "axis");
  if (!title.empty())
    svg.text({area.x + area.width / 2, area.bottom() + 34}, title, Anchor::kMiddle, "axis-label");
}

void draw_categories(Svg& svg, const Rect& area, const std::vector<std::string>& categories,
                     const LinearScale& x, std::string_view title) {
  std::size_t longest = 1;
  for (const auto& c : categories) longest = std::max(longest, c.size());
  const double band = categories.empty() ? area.width : area.width / categories.size();
  const auto every = static_cast<std::size_t>(
      std::max(1.0, std::ceil((static_cast<double>(longest) * kCharWidth + 4) / band)));
  svg.line({area.x, area.bottom()}, {area.right(), area.bottom()}, "axis");
  for (std::size_t i = 0; i < categories.size(); i += every) {
    const double px = x(static_cast<double>(i));
    svg.line({px, area.bottom()}, {px, area.bottom() + kTickLength}, "axis");
    svg.text({px, area.bottom() + 16}, categories[i], Anchor::kMiddle, "category-label");
  }
  if (!title.empty())
    svg.text({area.x + area.width / 2, area.bottom() + 34}, title, Anchor::kMiddle, "axis-label");
}

void draw_zero_line(Svg& svg, const Rect& area, const LinearScale& y) {
  const double lo = std::min(y.domain_from(), y.domain_to());
  const double hi = std::max(y.domain_from(), y.domain_to());
  if (lo < 0 && hi > 0) svg.line({area.x, y(0)}, {area.right(), y(0)}, "zero");
}

void draw_legend(Svg& svg, const Rect& area, const std::vector<LegendEntry>& entries) {
  constexpr double kSwatch = 10;
  constexpr double kGap = 14;
  double width = 0;
  for (const auto& e : entries)
    width += kSwatch + 4 + static_cast<double>(e.name.size()) * kCharWidth + kGap;
  double x = std::max(area.x, area.right() - width + kGap);
  const double y = std::max(2.0, area.y - 20);
  for (const auto& e : entries) {
    if (e.marker)
      draw_marker(svg, *e.marker, {x + kSwatch / 2, y + kSwatch / 2}, kSwatch / 2 - 1, e.css_class);
    else
      svg.rect({x, y, kSwatch, kSwatch}, e.css_class);
    svg.text({x + kSwatch + 4, y + kSwatch - 1}, e.name, Anchor::kStart, "legend-label");
    x += kSwatch + 4 + static_cast<double>(e.name.size()) * kCharWidth + kGap;
  }
}

ValueAxis value_axis(double lo, double hi, bool with_zero, double range_from, double range_to,
                     int target_count) {
  if (with_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  ValueAxis axis;
  axis.ticks = nice_ticks(lo, hi, target_count);
  axis.scale =
      LinearScale(axis.ticks.values.front(), axis.ticks.values.back(), range_from, range_to);
  return axis;
}

}  // namespace detail
}  // namespace rig::plot
