// The robust losses, after ceres' loss_function.h: rho is applied to the squared norm s of a
// reading's residual (a 3-vector for affine, a scalar for scalar), with scale a in nT:
//   l2      rho(s) = s
//   huber   rho(s) = s                 for s <= a^2,   2 a sqrt(s) - a^2  otherwise
//   cauchy  rho(s) = a^2 log(1 + s / a^2)
// weight(s) = rho'(s) is also the IRLS weight of the reading.
#pragma once

#include <cmath>

#include "rig/solver/fit.h"

namespace rig::solver::internal {

class LossFunction {
 public:
  LossFunction(Loss kind, double scale_nT) : kind_(kind), a_(scale_nT), a2_(scale_nT * scale_nT) {}

  Loss kind() const { return kind_; }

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

}  // namespace rig::solver::internal
