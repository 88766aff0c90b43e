// A 24-attitude sphere cover (as procedures/examples/sphere24.toml) for the scalar model,
// simulated with known truth from a fixed seed (tests only).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "simulation.h"

namespace rig::solver::testing {

// n near-uniform unit directions: the Fibonacci lattice z_i = 1 - (2i + 1)/n, longitude i times
// the golden angle.
inline std::vector<Vec3> fibonacci_sphere(int n) {
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> directions;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(1.0 - z * z);
    directions.emplace_back(r * std::cos(golden_angle * i), r * std::sin(golden_angle * i), z);
  }
  return directions;
}

// The attitude at which the site field, seen in the sensor frame (R^T F_site), points along
// `direction`: R turns `direction` onto F_site; its angles are those of R = Rz Ry Rx.
inline Attitude attitude_seeing(const Vec3& direction) {
  const Mat3 R = Eigen::Quaterniond::FromTwoVectors(direction, kSiteField_nT).toRotationMatrix();
  const Vec3 angles = R.eulerAngles(2, 1, 0);  // phi (z), gamma (y), theta (x), radians
  const double deg = 180.0 / std::numbers::pi;
  return {angles(0) * deg, angles(1) * deg, angles(2) * deg};
}

// One reading per direction of a 24-point Fibonacci sphere, only |F| given; every fourth one
// (6 of 24) held out as a test reading.
inline std::vector<ReadingPair> simulate_sphere24(const Simulation& sim, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ReadingPair> readings;
  const std::vector<Vec3> directions = fibonacci_sphere(24);
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const bool test = i % 4 == 3;
    readings.push_back(simulate_reading(sim, (test ? "t" : "f") + std::to_string(i),
                                        test ? ReadingSet::kTest : ReadingSet::kFit,
                                        attitude_seeing(directions[i]), rng));
  }
  return readings;
}

}  // namespace rig::solver::testing
