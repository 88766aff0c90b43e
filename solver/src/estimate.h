// What a model fit returns inside the solver, before fit() turns it into a FitResult.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "loss.h"
#include "rig/solver/fit.h"

namespace rig::solver::internal {

// What the models read their data through: a view of 3 x n (F, Fm) or n (|F|) columns without
// a copy, whether they are the readings' own (ReadingColumns) or a fold's. A const Matrix3Xd&
// here would copy a Map silently.
using Columns3 = Eigen::Ref<const Eigen::Matrix3Xd>;
using Column = Eigen::Ref<const Eigen::VectorXd>;

struct Estimate {
  Mat3 A = Mat3::Identity();  // affine only: Fm = A F + b
  Mat3 M = Mat3::Identity();  // F^ = M (Fm - b)
  Vec3 b = Vec3::Zero();
  std::vector<Parameter> parameters;  // filled when asked for
  // Full covariance of `parameters`, in their order (their std_error is the root of its
  // diagonal); empty unless statistics were asked for.
  Eigen::MatrixXd covariance;
  double condition_number = 0;
  // Per fit reading, the residual the loss sees: |A F + b - Fm| (affine) or
  // |M (Fm - b)| - |F| (scalar), nT.
  Eigen::VectorXd residual_nT;
  SolverSummary summary;
  double loss_scale_nT = 0;  // the robust loss's scale used (0 for l2)
  bool loss_scale_auto = false;
};

// What the caller wants beyond A, M and b: cross-validation refits skip the extras.
struct EstimateRequest {
  bool robust() const { return loss != Loss::kL2; }
  bool automatic_scale() const { return robust() && loss_scale_nT == kAutoLossScale; }

  Loss loss = Loss::kL2;
  double loss_scale_nT = kAutoLossScale;  // > 0: fixed; kAutoLossScale: estimated (fit.h)
  int max_evaluations = 500;
  bool with_statistics = true;  // standard errors, condition number, residuals
  // false: affine stops at the closed form (the l2 optimum already; used by cross-validation).
  bool refine = true;
  const Estimate* warm_start = nullptr;  // start NLopt here instead of the closed form
};

}  // namespace rig::solver::internal
