#include "rig/procedures/generators.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rig::procedures {

namespace {

// "s" + 7 of 24 -> "s07": numbers padded to the width of the largest, so labels sort.
std::string numbered(const std::string& prefix, std::size_t number, std::size_t count) {
  std::string digits = std::to_string(number);
  const std::size_t width = std::to_string(count).size();
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return prefix + digits;
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<PlannedAttitude> paper_attitudes(int line) {
  // Xu et al. 2012: Table 1 (fitting, t1..t8) and Table 2 (test, v1..v5), (phi, gamma, theta).
  struct Row {
    const char* label;
    double phi, gamma, theta;
    solver::ReadingSet set;
  };
  constexpr auto kFit = solver::ReadingSet::kFit;
  constexpr auto kTest = solver::ReadingSet::kTest;
  static constexpr Row kRows[] = {
      {"t1", 0, 0, 0, kFit},     {"t2", 45, 12, 16, kFit},    {"t3", 90, 4, -8, kFit},
      {"t4", 135, 20, 8, kFit},  {"t5", 180, 16, -12, kFit},  {"t6", 225, -8, 4, kFit},
      {"t7", 270, -4, 20, kFit}, {"t8", 315, 8, -20, kFit},   {"v1", 0, 32, -32, kTest},
      {"v2", 72, 8, -8, kTest},  {"v3", 144, 40, -24, kTest}, {"v4", 216, -16, 16, kTest},
      {"v5", 288, 24, 0, kTest},
  };
  std::vector<PlannedAttitude> out;
  for (const Row& row : kRows) {
    out.push_back({row.label, row.set, {row.phi, row.gamma, row.theta}, line});
  }
  return out;
}

std::vector<double> AxisRange::values() const {
  std::vector<double> out;
  // Counted, not accumulated, so that 0..315 step 45 ends on 315 exactly.
  const double span = (to_deg - from_deg) / step_deg;
  const auto count = static_cast<long long>(std::floor(span + 1e-9)) + 1;
  for (long long k = 0; k < count; ++k) out.push_back(from_deg + static_cast<double>(k) * step_deg);
  return out;
}

std::vector<PlannedAttitude> grid_attitudes(const std::array<AxisRange, 3>& ranges,
                                            const std::string& prefix, solver::ReadingSet set,
                                            int line) {
  const auto phis = ranges[0].values();
  const auto gammas = ranges[1].values();
  const auto thetas = ranges[2].values();
  const std::size_t count = phis.size() * gammas.size() * thetas.size();
  std::vector<PlannedAttitude> out;
  out.reserve(count);
  for (double phi : phis)
    for (double gamma : gammas)
      for (double theta : thetas)
        out.push_back({numbered(prefix, out.size() + 1, count), set, {phi, gamma, theta}, line});
  return out;
}

std::vector<Eigen::Vector3d> fibonacci_directions(int count) {
  // Point k at height z_k = 1 - (2k + 1) / N (equal-area bands) and azimuth k times the golden
  // angle pi (3 - sqrt 5), which spreads consecutive points as evenly as any rotation can.
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double azimuth = golden_angle * k;
    out.emplace_back(r * std::cos(azimuth), r * std::sin(azimuth), z);
  }
  return out;
}

DirectionSolution solve_direction(const Eigen::Vector3d& target, const Eigen::Vector3d& field,
                                  const drivers::RigProfile& profile) {
  return DirectionSolver(field, profile).solve(target);
}

namespace {

// The lattice of `size` points, solved; the reachable ones first, in lattice order.
std::vector<DirectionSolution> solve_lattice(const DirectionSolver& solver, int size,
                                             int* reachable) {
  std::vector<DirectionSolution> good, bad;
  for (const Eigen::Vector3d& target : fibonacci_directions(size)) {
    DirectionSolution s = solver.solve(target);
    (s.error_deg <= kReachable_deg ? good : bad).push_back(std::move(s));
  }
  *reachable = static_cast<int>(good.size());
  std::sort(bad.begin(), bad.end(),
            [](const auto& a, const auto& b) { return a.error_deg < b.error_deg; });
  good.insert(good.end(), bad.begin(), bad.end());
  return good;
}

}  // namespace

SphereCover sphere_cover(const SphereGenerator& generator, const Eigen::Vector3d& field,
                         const drivers::RigProfile& profile) {
  const DirectionSolver solver(field, profile);
  const int n = generator.count;
  const int cap = 20 * n;  // below 5% of the sphere the nearest reachable directions fill in
  int size = n;
  int reachable = 0;
  std::vector<DirectionSolution> solved = solve_lattice(solver, size, &reachable);
  // Grow the lattice in proportion to what is missing, then back off to the smallest size
  // that still has n reachable points.
  while (reachable < n && size < cap) {
    size = std::min(cap, std::max(size + 1, size * n / std::max(reachable, 1)));
    solved = solve_lattice(solver, size, &reachable);
  }
  while (size > n) {
    int fewer = 0;
    auto smaller = solve_lattice(solver, size - 1, &fewer);
    if (fewer < n) break;
    --size;
    solved = std::move(smaller);
  }
  SphereCover cover;
  cover.lattice_size = size;
  cover.reachable_fraction = static_cast<double>(std::min(reachable, n)) / size;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n) && k < solved.size(); ++k) {
    cover.attitudes.push_back({numbered(generator.prefix, k + 1, static_cast<std::size_t>(n)),
                               generator.set, solved[k].attitude, generator.line});
    cover.directions.push_back(solved[k].reached);
    cover.worst_error_deg = std::max(cover.worst_error_deg, solved[k].error_deg);
  }
  return cover;
}

void apply_random_holdout(std::vector<PlannedAttitude>& attitudes, int count, std::uint64_t seed) {
  std::vector<std::size_t> fit;
  for (std::size_t k = 0; k < attitudes.size(); ++k)
    if (attitudes[k].set == solver::ReadingSet::kFit) fit.push_back(k);
  if (count < 0 || static_cast<std::size_t>(count) > fit.size()) {
    throw std::invalid_argument("holdout of " + std::to_string(count) +
                                " attitudes, but there are " + std::to_string(fit.size()) +
                                " fit attitudes");
  }
  std::uint64_t state = seed;
  // Fisher-Yates from the back; the modulo bias (< 2^-50 for these sizes) does not matter.
  for (std::size_t k = fit.size(); k > 1; --k) {
    const std::size_t j = static_cast<std::size_t>(splitmix64(state) % k);
    std::swap(fit[k - 1], fit[j]);
  }
  for (int k = 0; k < count; ++k)
    attitudes[fit[static_cast<std::size_t>(k)]].set = solver::ReadingSet::kTest;
}

}  // namespace rig::procedures
