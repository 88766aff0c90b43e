// Attitude generators of `[[generate]]` and the holdout rule. Each returns attitudes in their
// natural order; labels are the generator's prefix and a number.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::procedures {

// The paper's attitudes (Xu et al. 2012, Tables 1 and 2): 8 fitting attitudes t1..t8, then 5
// test attitudes v1..v5.
std::vector<PlannedAttitude> paper_attitudes(int line);

// One axis of a grid: from, from + step, ... up to `to` (inclusive, within 1e-9).
struct AxisRange {
  double from_deg = 0.0;
  double to_deg = 0.0;
  double step_deg = 1.0;

  std::vector<double> values() const;
};

// Every combination, phi outermost, theta innermost; labels prefix1, prefix2, ...
std::vector<PlannedAttitude> grid_attitudes(const std::array<AxisRange, 3>& ranges,
                                            const std::string& prefix, solver::ReadingSet set,
                                            int line);

// N near-uniform unit vectors: the Fibonacci (golden-angle) lattice, z from near +1 to near -1
// (Gonzalez 2010, "Measurement of areas on a sphere using Fibonacci and latitude-longitude
// lattices").
std::vector<Eigen::Vector3d> fibonacci_directions(int count);

// The attitude within the profile's limits that turns the table-frame field direction `field`
// into the sensor-frame direction `target` (R^T field = target, R = attitude_rotation()), or
// the nearest one it can reach. Among the (one-parameter family of) exact solutions, it picks
// one with small middle and inner angles. Angles rounded to 0.01 degrees.
struct DirectionSolution {
  drivers::Attitude attitude;
  Eigen::Vector3d reached;  // R^T field, unit
  double error_deg = 0.0;   // angle between reached and target
};

// Precomputes R^T field over a 10-degree grid of the rig's reachable attitudes once; solve()
// then refines the best grid points by a compass (pattern) search that stays inside the
// limits. Build one to solve many directions.
class DirectionSolver {
 public:
  DirectionSolver(const Eigen::Vector3d& field, const drivers::RigProfile& profile);
  DirectionSolution solve(const Eigen::Vector3d& target) const;

 private:
  struct Candidate {
    drivers::Attitude attitude;
    Eigen::Vector3d seen;
  };
  Eigen::Vector3d seen(const drivers::Attitude& attitude) const;
  double error_deg(const drivers::Attitude& attitude, const Eigen::Vector3d& target) const;
  drivers::Attitude refine(drivers::Attitude start, const Eigen::Vector3d& target) const;
  drivers::Attitude clamp(drivers::Attitude attitude) const;

  Eigen::Vector3d field_;
  drivers::KinematicChain chain_;
  std::array<drivers::AxisLimits, 3> limits_;
  std::vector<Candidate> grid_;
};

DirectionSolution solve_direction(const Eigen::Vector3d& target, const Eigen::Vector3d& field,
                                  const drivers::RigProfile& profile);

// Sphere cover: N near-uniform directions of the part of the sphere the rig can show the
// field from. A rig with limited tilt axes cannot turn a dipping field upside down, so the
// reachable part is usually not the whole sphere: the cover is the smallest Fibonacci lattice
// of M >= N points of which N are reachable (within kReachable_deg), i.e. the lattice restricted
// to the reachable region, which stays near-uniform there. When fewer than N directions are
// reachable even with a dense lattice, the rest are the nearest reachable ones and
// `worst_error_deg` says how far off they are.
inline constexpr double kReachable_deg = 0.5;
struct SphereCover {
  std::vector<PlannedAttitude> attitudes;
  std::vector<Eigen::Vector3d> directions;  // reached, sensor frame
  double worst_error_deg = 0.0;
  int lattice_size = 0;             // M
  double reachable_fraction = 1.0;  // N / M: the share of the sphere the rig reaches, roughly
};
SphereCover sphere_cover(const SphereGenerator& generator, const Eigen::Vector3d& field,
                         const drivers::RigProfile& profile);

// Moves `count` of the fit attitudes to the test set: a Fisher-Yates shuffle of the fit
// attitudes' indices driven by splitmix64(seed), so the choice is the same on every platform.
// Throws std::invalid_argument when there are fewer than `count` fit attitudes.
void apply_random_holdout(std::vector<PlannedAttitude>& attitudes, int count, std::uint64_t seed);

}  // namespace rig::procedures
