// Fitting the scalar model: algebraic start, NLopt LD_LBFGS refinement, statistics.
#include "scalar.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "lbfgs.h"
#include "streaming_qr.h"

namespace rig::solver::internal {
namespace {

constexpr int kParameters = 9;
// Refinement passes with the automatic loss scale, at most (it settles in a few).
constexpr int kMaxScalePasses = 10;
using Square = Eigen::Matrix<double, kParameters, kParameters>;

// R of the Jacobian of e_i = |M (Fm_i - b)| - |F_i| in x, rows weighted by sqrt(w_i)
// (J = Q R, streamed: J itself is never stored):
//   de/dM_jk = u_j v_k / |u|,  de/d(b/s) = -s M^T u / |u|,  v = Fm - b, u = M v.
// Throws DataError when J is rank-deficient.
Square jacobian_factor(const ScalarParams& x, double scale_nT, const Columns3& measured,
                       const Eigen::VectorXd* weights) {
  Mat3 M;
  Vec3 b;
  unpack_scalar(x, scale_nT, &M, &b);
  StreamingQr<kParameters> qr(measured.cols());
  StreamingQr<kParameters>::Row row;
  for (Eigen::Index i = 0; i < measured.cols(); ++i) {
    const Vec3 v = measured.col(i) - b;
    const Vec3 u = M * v;
    const double root_w = weights ? std::sqrt((*weights)(i)) : 1.0;
    const double k = root_w / u.norm();
    for (int e = 0; e < 6; ++e) row(e) = k * u(kUpperEntries[e][0]) * v(kUpperEntries[e][1]);
    row.tail<3>() = (-k * scale_nT) * (M.transpose() * u).transpose();
    qr.add_row(row);
  }
  const Square R = qr.R();
  const Eigen::Index rank = Eigen::ColPivHouseholderQR<Square>(R).rank();
  if (rank < kParameters) {
    throw DataError(
        "scalar: M and b are not determined by these readings (the Jacobian has "
        "rank " +
        std::to_string(rank) +
        " < 9); add attitudes spread over "
        "the sphere");
  }
  return R;
}

void add_statistics(const ScalarParams& x, double scale_nT, const Columns3& measured,
                    const Column& total, const LossFunction& loss, Estimate* estimate) {
  const Eigen::Index n = measured.cols();
  Eigen::VectorXd weights(n);
  Eigen::VectorXd residuals(n);
  scalar_cost(x, scale_nT, measured, total, loss, nullptr, &weights, &residuals);
  estimate->residual_nT = residuals;

  // cov = s^2 (J^T W J)^-1, s^2 = sum w e^2 / (n - 9), in x; b's entries scale by s.
  const Square T = jacobian_factor(x, scale_nT, measured, &weights);
  const double dof = static_cast<double>(n) - kParameters;
  const double s2 = dof > 0 ? weights.dot(residuals.cwiseProduct(residuals)) / dof : 0.0;
  const Square T_inverse = T.inverse();
  const Square cov = s2 * T_inverse * T_inverse.transpose();
  // In the parameters' units: b = s x_b.
  Eigen::VectorXd to_units = Eigen::VectorXd::Ones(kParameters);
  to_units.tail<3>().setConstant(scale_nT);
  estimate->covariance = to_units.asDiagonal() * cov * to_units.asDiagonal();
  estimate->parameters.clear();
  for (int e = 0; e < 6; ++e) {
    const int j = kUpperEntries[e][0];
    const int k = kUpperEntries[e][1];
    estimate->parameters.push_back({"M" + std::to_string(j + 1) + std::to_string(k + 1),
                                    estimate->M(j, k), std::sqrt(cov(e, e))});
  }
  for (int j = 0; j < 3; ++j) {
    estimate->parameters.push_back(
        {"b" + std::to_string(j + 1), estimate->b(j), scale_nT * std::sqrt(cov(6 + j, 6 + j))});
  }
  // Condition number of the Jacobian at the solution with unit-norm columns.
  // (Dynamic size: GCC 12 warns falsely about the fixed-size 9x9 JacobiSVD.)
  Eigen::MatrixXd R = T;
  for (int k = 0; k < kParameters; ++k) R.col(k).normalize();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(R).singularValues();
  estimate->condition_number = sigma(0) / sigma(kParameters - 1);
}

// One NLopt refinement from x_start with at most `budget` evaluations, preconditioned:
// x = x_start + sqrt(n) T^-1 u, objective = cost / n, with W^1/2 J = Q T at the start, so that
// the Gauss-Newton Hessian in u is 2 I (as for affine). The result's u is in those variables
// (Refined::x is the point in the model's unknowns).
struct Preconditioned {
  ScalarParams start;
  Square T_inverse;
  double root_n;
  ScalarParams x(const double* u) const {
    return start + root_n * T_inverse * Eigen::Map<const ScalarParams>(u);
  }
};

Preconditioned precondition(const ScalarParams& x_start, double scale_nT, const Columns3& measured,
                            const Column& total, const LossFunction& loss) {
  Eigen::VectorXd weights(measured.cols());
  scalar_cost(x_start, scale_nT, measured, total, loss, nullptr, &weights, nullptr);
  return {x_start, jacobian_factor(x_start, scale_nT, measured, &weights).inverse(),
          std::sqrt(static_cast<double>(measured.cols()))};
}

struct Refined {
  LbfgsResult lbfgs;
  ScalarParams x;  // lbfgs.u in the model's unknowns
};

Refined refine(const ScalarParams& x_start, double scale_nT, const Columns3& measured,
               const Column& total, const LossFunction& loss, int budget) {
  const Preconditioned pre = precondition(x_start, scale_nT, measured, total, loss);
  const double inverse_n = 1.0 / static_cast<double>(measured.cols());
  const Objective objective = [&](const double* u, double* gradient) {
    ScalarParams grad;
    const double cost = scalar_cost(pre.x(u), scale_nT, measured, total, loss,
                                    gradient ? &grad : nullptr, nullptr, nullptr);
    if (gradient) {
      Eigen::Map<ScalarParams> out(gradient);
      out = (pre.root_n * inverse_n) * pre.T_inverse.transpose() * grad;
    }
    return cost * inverse_n;
  };
  LbfgsResult result = minimise_lbfgs(kParameters, objective, budget);
  const ScalarParams x = pre.x(result.u.data());
  return {std::move(result), x};
}

}  // namespace

ScalarParams pack_scalar(const Mat3& M, const Vec3& b, double scale_nT) {
  ScalarParams x;
  for (int e = 0; e < 6; ++e) x(e) = M(kUpperEntries[e][0], kUpperEntries[e][1]);
  x.tail<3>() = b / scale_nT;
  return x;
}

void unpack_scalar(const ScalarParams& x, double scale_nT, Mat3* M, Vec3* b) {
  M->setZero();
  for (int e = 0; e < 6; ++e) (*M)(kUpperEntries[e][0], kUpperEntries[e][1]) = x(e);
  *b = x.tail<3>() * scale_nT;
}

double scalar_cost(const ScalarParams& x, double scale_nT, const Columns3& measured,
                   const Column& total, const LossFunction& loss, ScalarParams* gradient,
                   Eigen::VectorXd* weights, Eigen::VectorXd* residuals) {
  Mat3 M;
  Vec3 b;
  unpack_scalar(x, scale_nT, &M, &b);
  Mat3 sum_uv = Mat3::Zero();  // sum of g u v^T, g = d rho / d e / |u|
  Vec3 sum_u = Vec3::Zero();   // sum of g u
  double cost = 0;
  for (Eigen::Index i = 0; i < measured.cols(); ++i) {
    const Vec3 v = measured.col(i) - b;
    const Vec3 u = M * v;
    const double norm = u.norm();
    const double e = norm - total(i);
    const double s = e * e;
    cost += loss.rho(s);
    if (gradient || weights) {
      const double w = loss.weight(s);
      if (weights) (*weights)(i) = w;
      const double g = 2.0 * w * e / norm;  // d rho(e^2) / de = 2 rho'(s) e
      sum_uv.noalias() += g * u * v.transpose();
      sum_u += g * u;
    }
    if (residuals) (*residuals)(i) = e;
  }
  if (gradient) {
    for (int e = 0; e < 6; ++e) (*gradient)(e) = sum_uv(kUpperEntries[e][0], kUpperEntries[e][1]);
    gradient->tail<3>() = -scale_nT * (M.transpose() * sum_u);
  }
  return cost;
}

Estimate fit_scalar(const Columns3& measured, const Column& total, const EstimateRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const Eigen::Index n = measured.cols();
  if (n < kParameters) {
    throw DataError("scalar: " + std::to_string(n) +
                    " fit readings; the model has 9 unknowns and needs at least 9");
  }
  check_not_planar(measured);
  const double scale_nT = total.mean();

  Estimate estimate;
  if (request.warm_start) {
    estimate.M = request.warm_start->M;
    estimate.b = request.warm_start->b;
    estimate.summary.algorithm = "warm start + NLopt LD_LBFGS";
  } else {
    algebraic_ellipsoid_start(measured, total, &estimate.M, &estimate.b);
    estimate.summary.algorithm = "algebraic ellipsoid (QR/SVD) + NLopt LD_LBFGS";
  }
  const ScalarParams x0 = pack_scalar(estimate.M, estimate.b, scale_nT);
  Eigen::VectorXd residuals(n);
  // The automatic scale of the residuals at x.
  const auto scale_at = [&](const ScalarParams& x) {
    scalar_cost(x, scale_nT, measured, total, LossFunction(Loss::kL2, 1.0), nullptr, nullptr,
                &residuals);
    return automatic_loss_scale(request.loss, residuals, 1, scale_nT);
  };
  const bool automatic = request.automatic_scale();
  double first_scale_nT = 1.0;  // l2 has none
  if (automatic) {
    first_scale_nT = scale_at(x0);
  } else if (request.robust()) {
    first_scale_nT = request.loss_scale_nT;
  }
  LossFunction loss(request.loss, first_scale_nT);

  // Refinement passes: one with a fixed scale; with the automatic scale, until the scale
  // re-estimated at a pass's solution settles. Each pass may use max_evaluations.
  ScalarParams x = x0;
  LbfgsResult refined;
  int evaluations = 0;
  int passes = 0;
  while (true) {
    Refined pass = refine(x, scale_nT, measured, total, loss, request.max_evaluations);
    refined = std::move(pass.lbfgs);
    x = pass.x;
    evaluations += refined.evaluations;
    ++passes;
    if (!automatic || passes == kMaxScalePasses) break;
    const double next = scale_at(x);
    if (scale_settled(loss.scale_nT(), next)) break;
    loss = LossFunction(request.loss, next);
  }
  if (automatic) {
    estimate.summary.algorithm += " (" + std::to_string(passes) +
                                  (passes == 1 ? " pass" : " passes") +
                                  ", loss scale re-estimated after each)";
  }
  if (request.robust()) {
    estimate.loss_scale_nT = loss.scale_nT();
    estimate.loss_scale_auto = automatic;
  }
  estimate.summary.initial_cost =
      scalar_cost(x0, scale_nT, measured, total, loss, nullptr, nullptr, nullptr);
  unpack_scalar(x, scale_nT, &estimate.M, &estimate.b);
  estimate.summary.termination = refined.termination;
  estimate.summary.end_state = refined.end_state;
  if (passes > 1 && !refined.converged) {
    estimate.summary.end_state += " (in the last of " + std::to_string(passes) +
                                  " refinement passes, " + std::to_string(evaluations) +
                                  " evaluations in all)";
  }
  estimate.summary.converged = refined.converged;
  if (refined.runs > 1) estimate.summary.algorithm += ", then LD_SLSQP from its best point";
  estimate.summary.iterations = evaluations;
  estimate.summary.final_cost = refined.value * static_cast<double>(n);
  if (request.with_statistics) add_statistics(x, scale_nT, measured, total, loss, &estimate);
  estimate.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return estimate;
}

}  // namespace rig::solver::internal
