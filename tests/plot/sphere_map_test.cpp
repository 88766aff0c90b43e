#include "rig/plot/sphere_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rig::plot {
namespace {

using std::numbers::pi;

MapPoint project(double x, double y, double z) {
  const auto p = lambert_equal_area({x, y, z});
  EXPECT_TRUE(p);
  return p.value_or(MapPoint{});
}

void expect_at(const MapPoint& p, Hemisphere h, double u, double v) {
  EXPECT_EQ(p.hemisphere, h);
  EXPECT_NEAR(p.disc.x, u, 1e-12);
  EXPECT_NEAR(p.disc.y, v, 1e-12);
}

TEST(LambertEqualArea, PutsThePolesAtTheCentresAndTheEquatorOnTheRim) {
  expect_at(project(0, 0, 1), Hemisphere::kUpper, 0, 0);
  expect_at(project(0, 0, -5), Hemisphere::kLower, 0, 0);  // any length
  expect_at(project(1, 0, 0), Hemisphere::kUpper, 1, 0);
  expect_at(project(0, 1, 0), Hemisphere::kUpper, 0, 1);
  expect_at(project(-1, -1, 0), Hemisphere::kUpper, -std::sqrt(0.5), -std::sqrt(0.5));
  // Just below the equator: on the lower disc's rim, seen from -z (y mirrored).
  const MapPoint below = project(0, 1, -1e-9);
  EXPECT_EQ(below.hemisphere, Hemisphere::kLower);
  EXPECT_NEAR(below.disc.y, -1, 1e-8);
}

TEST(LambertEqualArea, PutsKnownPolarAnglesAtRadiusSqrtOfOneMinusCosine) {
  // 60 deg from +z: Lambert's radius 2 sin(30 deg) = 1, over sqrt(2).
  expect_at(project(std::sin(pi / 3), 0, std::cos(pi / 3)), Hemisphere::kUpper, 1 / std::sqrt(2.0),
            0);
  // 45 deg from -z toward +y: radius 2 sin(22.5 deg) / sqrt(2), drawn downwards.
  expect_at(project(0, 1, -1), Hemisphere::kLower, 0, -std::sqrt(2.0) * std::sin(pi / 8));
  EXPECT_FALSE(lambert_equal_area({0, 0, 0}));
  EXPECT_FALSE(lambert_equal_area({std::nan(""), 0, 1}));
}

// The area of the projection of a closed curve on the sphere, sampled at `n` points: shoelace.
template <class Curve>
double projected_area(Curve curve, int n) {
  double twice = 0;
  Point prev = project(curve(0.0).x, curve(0.0).y, curve(0.0).z).disc;
  for (int i = 1; i <= n; ++i) {
    const Direction d = curve(static_cast<double>(i) / n);
    const Point p = project(d.x, d.y, d.z).disc;
    twice += prev.x * p.y - p.x * prev.y;
    prev = p;
  }
  return std::abs(twice) / 2;
}

// Along great-circle arcs a -> b -> c -> a (each a slerp), for t in [0, 1].
Direction triangle(const Direction& a, const Direction& b, const Direction& c, double t) {
  const Direction* ends[] = {&a, &b, &c, &a};
  const int edge = std::min(2, static_cast<int>(t * 3));
  const double s = t * 3 - edge;
  const Direction& p = *ends[edge];
  const Direction& q = *ends[edge + 1];
  const double omega = std::acos(p.x * q.x + p.y * q.y + p.z * q.z);
  const double wp = std::sin((1 - s) * omega) / std::sin(omega);
  const double wq = std::sin(s * omega) / std::sin(omega);
  return {wp * p.x + wq * q.x, wp * p.y + wq * q.y, wp * p.z + wq * q.z};
}

TEST(LambertEqualArea, HalvesTheAreaOfAnOctant) {
  // The octant x, y, z >= 0 is an eighth of the sphere, 4 pi / 8; the map halves every area.
  const auto octant = [](double t) { return triangle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, t); };
  EXPECT_NEAR(projected_area(octant, 30000), pi / 4, 1e-6);
}

TEST(LambertEqualArea, HalvesTheAreaOfACapAwayFromTheCentre) {
  // A cap of angular radius 20 deg about a direction 40 deg from +z: area 2 pi (1 - cos 20).
  const double r = 20 * pi / 180, c = 40 * pi / 180;
  const auto cap = [&](double t) {
    // The circle about +z at polar angle r, turned by c about the y axis.
    const double a = 2 * pi * t;
    const double x = std::sin(r) * std::cos(a), y = std::sin(r) * std::sin(a), z = std::cos(r);
    return Direction{x * std::cos(c) + z * std::sin(c), y, -x * std::sin(c) + z * std::cos(c)};
  };
  EXPECT_NEAR(projected_area(cap, 20000), pi * (1 - std::cos(r)), 1e-6);
}

TEST(LambertEqualArea, MapsBandsOfEqualAreaToRingsOfEqualArea) {
  // Archimedes: bands between equally spaced z have equal areas on the sphere.
  double previous = -1;
  for (int k = 0; k < 5; ++k) {
    const double z0 = 0.2 * k, z1 = 0.2 * (k + 1);
    const auto ring = [](double z) {  // area inside the circle of constant z (upper disc)
      return projected_area(
          [z](double t) {
            const double s = std::sqrt(1 - z * z);
            return Direction{s * std::cos(2 * pi * t), s * std::sin(2 * pi * t), z};
          },
          20000);
    };
    const double band = ring(z0) - ring(z1);
    EXPECT_NEAR(band, pi * 0.2, 1e-6) << k;  // 2 pi 0.2 on the sphere, halved
    if (previous >= 0) {
      EXPECT_NEAR(band, previous, 1e-6);
    }
    previous = band;
  }
}

TEST(SphereMap, DrawsEachDirectionOnItsHemispheresDisc) {
  SphereMap map;
  map.label = "coverage";
  map.series = {{"fit", "", {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}}, {"up", "x", "down"}}};
  const SphereMapLayout layout = layout_sphere_map(map);
  ASSERT_EQ(layout.marks.size(), 3u);
  EXPECT_DOUBLE_EQ(layout.marks[0].at.x, layout.upper_centre.x);
  EXPECT_DOUBLE_EQ(layout.marks[0].at.y, layout.upper_centre.y);
  EXPECT_DOUBLE_EQ(layout.marks[1].at.x, layout.upper_centre.x + layout.radius);
  EXPECT_DOUBLE_EQ(layout.marks[2].at.x, layout.lower_centre.x);
  EXPECT_GT(layout.lower_centre.x, layout.upper_centre.x + 2 * layout.radius);
  const std::string svg = render_sphere_map(map);
  EXPECT_NE(svg.find("<title>down</title></circle>"), std::string::npos);
}

}  // namespace
}  // namespace rig::plot
