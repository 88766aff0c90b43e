#include "design_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "rig/drivers/kinematics.h"
#include "rig/solver/data_error.h"

namespace rig::procedures::internal {

namespace {

constexpr double kContinuousStep_deg = 30.0;
constexpr double kLimitedStep_deg = 22.5;  // about: the range is split evenly
constexpr int kMaxPasses = 20;
// Objective of a set that cannot reach the target (or fit the minutes): above any real time,
// and still smaller the closer it comes, so that the exchange climbs towards feasibility.
constexpr double kInfeasible = 1e9;

double round_centi(double deg) { return std::round(deg * 100.0) / 100.0; }

std::vector<double> axis_values(const drivers::AxisLimits& limits) {
  std::vector<double> out;
  if (limits.continuous) {
    for (double a = 0; a < 360.0; a += kContinuousStep_deg) out.push_back(a);
    return out;
  }
  const double low = limits.min_deg + kDesignLimitMargin_deg;
  const double high = limits.max_deg - kDesignLimitMargin_deg;
  if (!(high > low)) return {round_centi((limits.min_deg + limits.max_deg) / 2)};
  const int steps = std::max(1, static_cast<int>(std::lround((high - low) / kLimitedStep_deg)));
  for (int k = 0; k <= steps; ++k) out.push_back(round_centi(low + (high - low) * k / steps));
  return out;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
         3.14159265358979323846;
}

}  // namespace

DesignSearch::DesignSearch(const DesignRequest& request, const drivers::RigProfile& profile,
                           const Eigen::Vector3d& field_nT, const solver::DesignNoise& noise,
                           int max_samples)
    : request_(request),
      limits_(profile.turntable.limits),
      phases_(request.model == solver::Model::kAttitude ? 1 : 2),
      field_norm_nT_(field_nT.norm()),
      max_samples_(max_samples) {
  for (int k = 0; k < 3; ++k) {
    white2_ = std::max(white2_, std::pow(noise.sensor.white_nT(k), 2));
    floor2_ = std::max(floor2_, std::pow(noise.sensor.floor_nT(k), 2));
  }
  const std::vector<double> phi = axis_values(limits_[0]), gamma = axis_values(limits_[1]),
                            theta = axis_values(limits_[2]);
  for (double p : phi)
    for (double g : gamma)
      for (double t : theta) {
        const drivers::Attitude a{p, g, t};
        const Eigen::Vector3d seen =
            drivers::attitude_rotation(profile.kinematics, a).transpose() * field_nT;
        const solver::DesignPoint point{seen, solver::ReadingSet::kFit, 1};
        candidates_.push_back({a, seen, solver::point_information(request.model, point, noise)});
      }
  const std::size_t n = candidates_.size();
  moves_s_.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    from_home_s_.push_back(
        static_cast<float>(move_time_s(drivers::Attitude{}, candidates_[i].attitude, limits_)));
    for (std::size_t j = 0; j < n; ++j)
      moves_s_[i * n + j] = static_cast<float>(
          move_time_s(candidates_[i].attitude, candidates_[j].attitude, limits_));
  }
}

double DesignSearch::noise_scale(double samples) const {
  return std::sqrt((white2_ / samples + floor2_) / (white2_ + floor2_));
}

// Nearest-neighbour tour from home, once per phase: the exchange's rough move time (the final
// plan orders each set with the planner itself).
double DesignSearch::tour_s(const std::vector<std::size_t>& set) const {
  std::vector<bool> done(set.size(), false);
  std::optional<std::size_t> at;  // none: home
  double total = 0;
  for (std::size_t step = 0; step < set.size(); ++step) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < set.size(); ++k) {
      if (done[k]) continue;
      const double t = at ? move_s(*at, set[k]) : from_home_s_[set[k]];
      if (t < best) best = t, next = k;
    }
    done[next] = true;
    at = set[next];
    total += best;
  }
  return total * phases_;
}

// The rig time the set needs for the target (or, within minutes, its worst field error), from
// the covariance at one sample scaled by the noise of the mean of s samples.
double DesignSearch::objective(const std::vector<std::size_t>& set,
                               const Eigen::MatrixXd& information) const {
  Eigen::VectorXd variance;
  try {
    variance = solver::information_covariance(request_.model, information).diagonal();
  } catch (const solver::DataError&) {
    return std::numeric_limits<double>::infinity();  // singular: no samples help
  }
  const Eigen::Index matrix = variance.size() - 3;  // A or M first, then b (prediction.h)
  double offset = 0, entry = 0;
  for (Eigen::Index k = 0; k < variance.size(); ++k) {
    double& worst = k < matrix ? entry : offset;
    worst = std::max(worst, std::sqrt(variance(k)));
  }
  const double steps = static_cast<double>(set.size() * static_cast<std::size_t>(phases_));
  const double fixed_s =
      tour_s(set) + steps * std::chrono::duration<double>(request_.sampling.settle_time).count();
  const double per_sample_s = steps / request_.sampling.rate_hz;
  const DesignTarget& target = request_.target;
  if (target.minutes) {
    const double samples =
        std::min<double>(max_samples_, (*target.minutes * 60 - fixed_s) / per_sample_s);
    if (samples < 1) return kInfeasible + fixed_s;
    return std::max(offset, entry * field_norm_nT_) * noise_scale(samples);
  }
  double ratio = 0;  // the worst standard error over its target, at one sample
  if (target.offset_nT) ratio = std::max(ratio, offset / *target.offset_nT);
  if (target.matrix_ppm) ratio = std::max(ratio, entry * 1e6 / *target.matrix_ppm);
  // noise_scale(s) * ratio <= 1: white2 / s + floor2 <= (white2 + floor2) / ratio^2.
  const double room = (white2_ + floor2_) / (ratio * ratio) - floor2_;
  const double samples = room > 0 ? std::max(1.0, white2_ / room) : 2.0 * max_samples_;
  if (samples > max_samples_) return kInfeasible * (1 + ratio * noise_scale(max_samples_));
  return fixed_s + samples * per_sample_s;
}

std::vector<std::size_t> DesignSearch::select(int n) const {
  // Start: spread directions (each the candidate furthest from those taken), from home's.
  std::vector<std::size_t> set{0};
  for (std::size_t k = 0; k < candidates_.size(); ++k)
    if (candidates_[k].attitude.phi_deg == 0 && candidates_[k].attitude.gamma_deg == 0 &&
        candidates_[k].attitude.theta_deg == 0)
      set = {k};
  while (set.size() < static_cast<std::size_t>(n)) set.push_back(test_set(set, 1).front());
  Eigen::MatrixXd information =
      Eigen::MatrixXd::Zero(candidates_[0].information.rows(), candidates_[0].information.cols());
  for (std::size_t k : set) information += candidates_[k].information;
  double current = objective(set, information);
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < set.size(); ++i) {
      std::size_t best = set[i];
      double best_value = current;
      for (std::size_t c = 0; c < candidates_.size(); ++c) {
        if (std::find(set.begin(), set.end(), c) != set.end()) continue;
        std::vector<std::size_t> trial = set;
        trial[i] = c;
        const Eigen::MatrixXd swapped =
            information - candidates_[set[i]].information + candidates_[c].information;
        const double value = objective(trial, swapped);
        if (value < best_value * (1 - 1e-9)) best = c, best_value = value;
      }
      if (best == set[i]) continue;
      information += candidates_[best].information - candidates_[set[i]].information;
      set[i] = best;
      current = best_value;
      improved = true;
    }
    if (!improved) break;
  }
  return set;
}

std::vector<std::size_t> DesignSearch::test_set(const std::vector<std::size_t>& fit,
                                                int count) const {
  std::vector<std::size_t> taken = fit, out;
  for (int t = 0; t < count; ++t) {
    std::size_t best = 0;
    double best_gap = -1;
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      double gap = 180.0;
      for (std::size_t k : taken)
        gap = std::min(gap, angle_deg(candidates_[c].field_nT, candidates_[k].field_nT));
      if (gap > best_gap + 1e-9) best = c, best_gap = gap;
    }
    taken.push_back(best);
    out.push_back(best);
  }
  return out;
}

}  // namespace rig::procedures::internal
