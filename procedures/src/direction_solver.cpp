#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rig/procedures/generators.h"

namespace rig::procedures {

namespace {

constexpr double kGridStep_deg = 10.0;
// Degrees of direction error one degree of middle + inner tilt is worth when choosing between
// grid points: enough to break the redundancy, far too little to prefer a worse direction.
constexpr double kTiltWeight = 0.02;
constexpr int kRefinedCandidates = 3;
constexpr double kRoundTo_deg = 0.01;
// Generated attitudes stay this far inside an axis' limits: a real table may trip its limit
// switch exactly at the limit.
constexpr double kLimitMargin_deg = 0.5;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and a.b is accurate at small angles, where acos is not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

std::vector<double> axis_grid(const drivers::AxisLimits& limits) {
  const double from = limits.continuous ? 0.0 : limits.min_deg;
  const double span = limits.continuous ? 360.0 : limits.max_deg - limits.min_deg;
  const int intervals = std::max(1, static_cast<int>(std::ceil(span / kGridStep_deg)));
  const int points = limits.continuous ? intervals : intervals + 1;  // 360 is 0 again
  std::vector<double> out;
  for (int k = 0; k < points; ++k) out.push_back(from + span * k / intervals);
  return out;
}

double tilt(const drivers::Attitude& attitude) {
  return std::abs(attitude.gamma_deg) + std::abs(attitude.theta_deg);
}

}  // namespace

DirectionSolver::DirectionSolver(const Eigen::Vector3d& field, const drivers::RigProfile& profile)
    : field_(field.normalized()), chain_(profile.kinematics), limits_(profile.turntable.limits) {
  for (double phi : axis_grid(limits_[0]))
    for (double gamma : axis_grid(limits_[1]))
      for (double theta : axis_grid(limits_[2])) {
        const drivers::Attitude attitude{phi, gamma, theta};
        grid_.push_back({attitude, seen(attitude)});
      }
}

Eigen::Vector3d DirectionSolver::seen(const drivers::Attitude& attitude) const {
  return drivers::attitude_rotation(chain_, attitude).transpose() * field_;
}

double DirectionSolver::error_deg(const drivers::Attitude& attitude,
                                  const Eigen::Vector3d& target) const {
  return angle_deg(seen(attitude), target);
}

drivers::Attitude DirectionSolver::clamp(drivers::Attitude attitude) const {
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const drivers::AxisLimits& limits = limits_[axis];
    if (limits.continuous) {
      attitude[axis] = std::fmod(attitude[axis], 360.0);
      if (attitude[axis] < 0) attitude[axis] += 360.0;
    } else {
      const double margin = std::min(kLimitMargin_deg, (limits.max_deg - limits.min_deg) / 4);
      attitude[axis] = std::clamp(attitude[axis], limits.min_deg + margin, limits.max_deg - margin);
    }
  }
  return attitude;
}

drivers::Attitude DirectionSolver::refine(drivers::Attitude at,
                                          const Eigen::Vector3d& target) const {
  double best = error_deg(at, target);
  for (double step = kGridStep_deg / 2; step > 1e-4;) {
    bool moved = false;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        drivers::Attitude trial = at;
        trial[axis] += sign * step;
        trial = clamp(trial);
        const double e = error_deg(trial, target);
        if (e < best) {
          best = e;
          at = trial;
          moved = true;
        }
      }
    }
    if (!moved) step /= 2;
  }
  return at;
}

DirectionSolution DirectionSolver::solve(const Eigen::Vector3d& target_in) const {
  const Eigen::Vector3d target = target_in.normalized();
  std::vector<std::pair<double, std::size_t>> scored;
  scored.reserve(grid_.size());
  for (std::size_t k = 0; k < grid_.size(); ++k) {
    scored.emplace_back(angle_deg(grid_[k].seen, target) + kTiltWeight * tilt(grid_[k].attitude),
                        k);
  }
  const auto keep = std::min<std::size_t>(kRefinedCandidates, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(keep),
                    scored.end());

  DirectionSolution best;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < keep; ++c) {
    drivers::Attitude at = refine(grid_[scored[c].second].attitude, target);
    for (std::size_t axis = 0; axis < 3; ++axis)
      at[axis] = std::round(at[axis] / kRoundTo_deg) * kRoundTo_deg;
    at = clamp(at);
    const double error = error_deg(at, target);
    const double score = error + kTiltWeight * tilt(at);
    if (score < best_score) {
      best_score = score;
      best = {at, seen(at), error};
    }
  }
  return best;
}

}  // namespace rig::procedures
