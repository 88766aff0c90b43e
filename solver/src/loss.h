// The robust losses, after ceres' loss_function.h: rho is applied to the squared norm s of a
// reading's residual (a 3-vector for affine, a scalar for scalar), with scale a in nT:
//   l2      rho(s) = s
//   huber   rho(s) = s                 for s <= a^2,   2 a sqrt(s) - a^2  otherwise
//   cauchy  rho(s) = a^2 log(1 + s / a^2)
// weight(s) = rho'(s) is also the IRLS weight of the reading.
//
// The automatic scale (FitOptions::loss_scale_nT = kAutoLossScale) is a = k sigma, sigma the
// robust scale of the residuals (robust_sigma()) and k the loss's tuning constant for 95 %
// asymptotic efficiency at Gaussian residuals (tuning_constant()), as in robust regression
// packages (statsmodels RLM's HuberT(t = 1.345) on residuals divided by a MAD scale; R's
// MASS::rlm).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "rig/solver/fit.h"

namespace rig::solver::internal {

class LossFunction {
 public:
  LossFunction(Loss kind, double scale_nT) : kind_(kind), a_(scale_nT), a2_(scale_nT * scale_nT) {}

  Loss kind() const { return kind_; }
  double scale_nT() const { return a_; }

  double rho(double s) const {
    switch (kind_) {
      case Loss::kL2:
        return s;
      case Loss::kHuber:
        return s <= a2_ ? s : 2.0 * a_ * std::sqrt(s) - a2_;
      case Loss::kCauchy:
        return a2_ * std::log1p(s / a2_);
    }
    return s;
  }

  double weight(double s) const {
    switch (kind_) {
      case Loss::kL2:
        return 1.0;
      case Loss::kHuber:
        return s <= a2_ ? 1.0 : a_ / std::sqrt(s);
      case Loss::kCauchy:
        return 1.0 / (1.0 + s / a2_);
    }
    return 1.0;
  }

 private:
  Loss kind_;
  double a_;
  double a2_;
};

// Median of |r| for Gaussian r of unit sigma per axis is sqrt(chi2_p median): 0.67449 for p = 1
// (so that sigma = 1.4826 MAD), sqrt(2.365974) = 1.53817 for p = 3.
inline constexpr double kChi1Median = 0.4549364;
inline constexpr double kChi3Median = 2.365974;

// Tuning constants k, in sigmas of one axis, at which the M-estimator with the loss applied to
// |r| (r of `dimension` 1 or 3 components) has 95 % of the least-squares efficiency for
// Gaussian residuals. For a radial psi(d), d = |r| / sigma, that efficiency is
//   (E[(1 - 1/p) psi(d)/d + psi'(d)/p])^2 / (E[psi(d)^2] / p),  d ~ chi_p
// (Maronna, Martin & Yohai, Robust Statistics, 2006, sec. 6.10 for the location case; the
// regression case has the same factor); Huber psi = min(d, k), Cauchy psi = d / (1 + d^2/k^2).
// p = 1 gives the classical 1.345 and 2.385 (Holland & Welsch 1977); p = 3 was integrated
// numerically the same way (and checked against p = 1).
inline double tuning_constant(Loss kind, int dimension) {
  const bool vector = dimension == 3;
  switch (kind) {
    case Loss::kHuber:
      return vector ? 1.628 : 1.345;
    case Loss::kCauchy:
      return vector ? 2.666 : 2.385;
    case Loss::kL2:
      return 1.0;
  }
  return 1.0;
}

inline double median(Eigen::VectorXd values) {
  const auto n = static_cast<std::size_t>(values.size());
  auto* middle = values.data() + n / 2;
  std::nth_element(values.data(), middle, values.data() + n);
  return *middle;
}

// The robust per-axis sigma of residuals with magnitudes |r_i| (r of `dimension` 1 or 3):
// median |r| / sqrt(chi2_p median), i.e. 1.4826 MAD (about 0) for a scalar residual. 0 for none.
inline double robust_sigma(const Eigen::VectorXd& magnitudes, int dimension) {
  if (magnitudes.size() == 0) return 0;
  return median(magnitudes.cwiseAbs()) / std::sqrt(dimension == 3 ? kChi3Median : kChi1Median);
}

// Below this fraction of the mean |F|, a robust sigma is taken as this floor: a perfect fit
// would otherwise give a = 0. 1e-6 is 0.05 nT in the Earth's field, below the noise of any
// magnetometer the rig calibrates, so it only ever acts on (near) noise-free data.
inline constexpr double kSigmaFloorRelative = 1e-6;

// The automatic scale a = k max(sigma, floor) for residual magnitudes |r_i|; mean_total_nT is
// the mean |F| of the readings (for the floor).
// (A field below 1 nT is no field a calibration is made in; it counts as 1 nT for the floor, so
// that the floor, and with it a, is never 0.)
inline double automatic_loss_scale(Loss kind, const Eigen::VectorXd& magnitudes, int dimension,
                                   double mean_total_nT) {
  const double floor_nT = kSigmaFloorRelative * std::max(mean_total_nT, 1.0);
  const double sigma = std::max(robust_sigma(magnitudes, dimension), floor_nT);
  return tuning_constant(kind, dimension) * sigma;
}

// The automatic scale is re-estimated after each reweighting (IRLS step, or refinement pass for
// scalar) until it changes by less than this fraction.
inline constexpr double kScaleSettledRelative = 1e-3;
inline bool scale_settled(double previous_nT, double next_nT) {
  return std::abs(next_nT - previous_nT) <= kScaleSettledRelative * previous_nT;
}

}  // namespace rig::solver::internal
