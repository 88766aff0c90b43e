// Directions on an equal-area map of the sphere: the Lambert azimuthal equal-area projection,
// one disc per hemisphere (Snyder, "Map Projections: A Working Manual", USGS 1987, p. 182).
//
// For a unit direction (x, y, z) the upper hemisphere (z >= 0), centred on +z and seen from
// outside (from +z: x to the right, y up), maps to
//     (u, v) = (x, y) / sqrt(1 + z),
// and the lower one (z < 0), centred on -z and also seen from outside (from -z, x still to the
// right, so y points down), to
//     (u, v) = (x, -y) / sqrt(1 - z).
// This is Lambert's map (radius 2 sin(theta/2) at the polar angle theta from the disc's centre)
// scaled by 1/sqrt(2), so that each equator is the unit circle: r^2 = 1 - cos(theta), and a cap
// of area 2 pi (1 - cos theta) becomes a disc of area pi r^2, half of it. Every region keeps
// half its area: equal areas on the sphere stay equal on the map, so the density of points
// is honest (not so on an azimuth/elevation plot, which crowds the poles).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rig/plot/svg.h"

namespace rig::plot {

struct Direction {
  double x = 0;
  double y = 0;
  double z = 0;
};

enum class Hemisphere { kUpper, kLower };  // z >= 0, z < 0

struct MapPoint {
  Hemisphere hemisphere = Hemisphere::kUpper;
  Point disc;  // in the unit disc of its hemisphere, v up (not SVG's y)
};

// The direction of `d` (any length) on the map; nullopt for a zero or non-finite vector.
std::optional<MapPoint> lambert_equal_area(const Direction& d);

struct SphereSeries {
  std::string name;
  std::string css_class;  // empty: default_series_class(index)
  std::vector<Direction> directions;
  std::vector<std::string> tooltips;  // one per direction, or none
};

struct SphereMap {
  std::string label;
  std::vector<SphereSeries> series;
  double width = 720;
  double height = 380;
  double marker_radius = 4;
};

struct SphereMark {
  std::size_t series = 0;
  std::size_t index = 0;
  Hemisphere hemisphere = Hemisphere::kUpper;
  Point at;  // SVG coordinates
};

struct SphereMapLayout {
  Point upper_centre;  // SVG coordinates of the discs' centres
  Point lower_centre;
  double radius = 0;  // of both discs, in the viewBox's units
  std::vector<SphereMark> marks;
};

// Two discs side by side (upper hemisphere left), titles above, a legend below.
SphereMapLayout layout_sphere_map(const SphereMap& map);
// A map point in SVG coordinates under `layout`.
Point to_svg(const SphereMapLayout& layout, const MapPoint& point);

// The <svg>: discs with a graticule (polar angles 30 and 60 deg, meridians every 45 deg),
// axis names at the rims, one <circle> per direction.
std::string render_sphere_map(const SphereMap& map);

}  // namespace rig::plot
