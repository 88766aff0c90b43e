#include "rig/plot/sphere_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "chart_frame.h"
#include "rig/plot/chart.h"

namespace rig::plot {

std::optional<MapPoint> lambert_equal_area(const Direction& d) {
  const double n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  if (!std::isfinite(n) || n == 0) return std::nullopt;
  const double x = d.x / n, y = d.y / n, z = d.z / n;
  // sqrt(1 + |z|) >= 1: no cancellation near either pole.
  if (z >= 0) return MapPoint{Hemisphere::kUpper, {x / std::sqrt(1 + z), y / std::sqrt(1 + z)}};
  return MapPoint{Hemisphere::kLower, {x / std::sqrt(1 - z), -y / std::sqrt(1 - z)}};
}

namespace {
constexpr double kTitleHeight = 26;
constexpr double kLegendHeight = 24;
constexpr double kRimLabelRoom = 18;
}  // namespace

SphereMapLayout layout_sphere_map(const SphereMap& map) {
  SphereMapLayout layout;
  const double half = map.width / 2;
  const double room_y = map.height - kTitleHeight - kLegendHeight - 2 * kRimLabelRoom;
  layout.radius = std::max(1.0, std::min(half / 2 - kRimLabelRoom, room_y / 2));
  const double cy = kTitleHeight + kRimLabelRoom + layout.radius;
  layout.upper_centre = {half / 2, cy};
  layout.lower_centre = {half + half / 2, cy};
  for (std::size_t s = 0; s < map.series.size(); ++s) {
    const auto& directions = map.series[s].directions;
    for (std::size_t i = 0; i < directions.size(); ++i)
      if (const auto p = lambert_equal_area(directions[i]))
        layout.marks.push_back({s, i, p->hemisphere, to_svg(layout, *p)});
  }
  return layout;
}

Point to_svg(const SphereMapLayout& layout, const MapPoint& point) {
  const Point& c =
      point.hemisphere == Hemisphere::kUpper ? layout.upper_centre : layout.lower_centre;
  return {c.x + layout.radius * point.disc.x, c.y - layout.radius * point.disc.y};
}

namespace {

void draw_disc(Svg& svg, Point c, double radius, bool upper) {
  svg.circle(c, radius, "disc");
  // Polar angles 30 and 60 deg from the disc's centre: r = sqrt(1 - cos(theta)).
  for (const double theta_deg : {30.0, 60.0})
    svg.circle(c, radius * std::sqrt(1 - std::cos(theta_deg * std::numbers::pi / 180)),
               "graticule");
  for (int k = 0; k < 4; ++k) {
    const double a = k * std::numbers::pi / 4;
    svg.line({c.x - radius * std::cos(a), c.y - radius * std::sin(a)},
             {c.x + radius * std::cos(a), c.y + radius * std::sin(a)}, "graticule");
  }
  // Seen from outside: +y is up on the upper disc, down on the lower.
  const double off = radius + 5;
  svg.text({c.x + off, c.y + 4}, "+x", Anchor::kStart, "tick-label");
  svg.text({c.x - off, c.y + 4}, "\xE2\x88\x92x", Anchor::kEnd, "tick-label");
  svg.text({c.x, c.y - off}, upper ? "+y" : "\xE2\x88\x92y", Anchor::kMiddle, "tick-label");
  svg.text({c.x, c.y + off + 9}, upper ? "\xE2\x88\x92y" : "+y", Anchor::kMiddle, "tick-label");
}

}  // namespace

void detail::draw_sphere_discs(Svg& svg, const SphereMapLayout& layout) {
  svg.text({layout.upper_centre.x, 16}, "z \xE2\x89\xA5 0, seen from +z", Anchor::kMiddle,
           "axis-label");
  svg.text({layout.lower_centre.x, 16}, "z < 0, seen from \xE2\x88\x92z", Anchor::kMiddle,
           "axis-label");
  draw_disc(svg, layout.upper_centre, layout.radius, true);
  draw_disc(svg, layout.lower_centre, layout.radius, false);
}

std::string render_sphere_map(const SphereMap& map) {
  const SphereMapLayout layout = layout_sphere_map(map);
  Svg svg(map.width, map.height, map.label, "chart sphere-map");
  detail::draw_sphere_discs(svg, layout);
  svg.begin_group("marks");
  for (const auto& m : layout.marks) {
    const auto& series = map.series[m.series];
    const std::string css =
        (series.css_class.empty() ? default_series_class(m.series) : series.css_class) + " mark";
    svg.circle(m.at, map.marker_radius, css,
               m.index < series.tooltips.size() ? series.tooltips[m.index] : "");
  }
  svg.end_group();
  // Legend centred under the discs.
  double x = map.width / 2 - 60 * static_cast<double>(map.series.size());
  const double y = map.height - kLegendHeight / 2;
  for (std::size_t s = 0; s < map.series.size(); ++s) {
    const auto& series = map.series[s];
    svg.circle({x, y - 4}, 4,
               series.css_class.empty() ? default_series_class(s) : series.css_class);
    svg.text({x + 8, y}, series.name + " (" + std::to_string(series.directions.size()) + ")",
             Anchor::kStart, "legend-label");
    x += 120;
  }
  return svg.str();
}

}  // namespace rig::plot
