// Fitting the affine model: closed-form QR start, IRLS for robust losses, NLopt refinement.
#include "affine.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <string>

#include "lbfgs.h"

namespace rig::solver::internal {
namespace {

// IRLS steps after the closed form for robust losses: they move the start into the basin the
// robust loss prefers (most of the way for Huber), so LBFGS only polishes. With a fixed scale,
// always this many; with the automatic scale, until the scale settles, at most the second.
constexpr int kIrlsSteps = 5;
constexpr int kMaxAutomaticIrlsSteps = 50;

// Theta = start + sqrt(n) T^-1 U, objective = cost / n: with sqrt(W)[f 1] = Q T, the
// Gauss-Newton Hessian in U is then 2 I and U is in nT of RMS residual change per reading.
struct Preconditioner {
  Theta start;
  Eigen::Matrix4d T_inverse;
  double root_n;

  Theta theta(const double* u) const {
    const Eigen::Map<const Theta> U(u);
    return start + root_n * T_inverse * U;
  }
};

void add_statistics(const AffineFrame& frame, const Columns3& reference, const Columns3& measured,
                    const LossFunction& loss, const Theta& theta,
                    const Eigen::Matrix4d& T_unweighted, Estimate* estimate) {
  const Eigen::Index n = reference.cols();
  Eigen::VectorXd weights(n);
  Eigen::VectorXd norms(n);
  affine_cost(frame, theta, reference, measured, loss, nullptr, &weights, &norms);
  estimate->residual_nT = norms;

  // cov = s^2 (J^T W J)^-1 with s^2 = sum w |r|^2 / (m - p), m = 3n, p = 12; W = rho'(s) at the
  // solution (1 for l2), i.e. the covariance of the equivalent weighted least squares.
  Eigen::Matrix4d T = T_unweighted;
  if (loss.kind() != Loss::kL2) solve_affine_linear(frame, reference, measured, &weights, &T);
  const double dof = 3.0 * static_cast<double>(n) - 12.0;
  const double s2 = dof > 0 ? weights.dot(norms.cwiseProduct(norms)) / dof : 0.0;
  const Eigen::Matrix4d T_inverse = T.inverse();
  const Eigen::Matrix4d L = frame.to_affine_jacobian();
  const Eigen::Matrix4d cov = s2 * L * T_inverse * T_inverse.transpose() * L.transpose();

  // Parameters in the order A11..A33, b1..b3: A_jk is row j, column k of the 4x4 block,
  // b_j its column 3; different rows j are uncorrelated.
  estimate->covariance = Eigen::MatrixXd::Zero(12, 12);
  const auto index = [](int row, int column) { return column < 3 ? 3 * row + column : 9 + row; };
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) estimate->covariance(index(j, k), index(j, l)) = cov(k, l);
  estimate->parameters.clear();
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      estimate->parameters.push_back({"A" + std::to_string(j + 1) + std::to_string(k + 1),
                                      estimate->A(j, k), std::sqrt(cov(k, k))});
    }
  }
  for (int j = 0; j < 3; ++j) {
    estimate->parameters.push_back(
        {"b" + std::to_string(j + 1), estimate->b(j), std::sqrt(cov(3, 3))});
  }

  // Condition number of the design [F 1] with each column scaled to unit norm (so that units
  // and the field's magnitude do not count): its singular values are those of T G D.
  Eigen::Matrix4d design_R = T_unweighted * frame.uncentring();
  for (int k = 0; k < 4; ++k) design_R.col(k).normalize();
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(design_R);
  const Eigen::Vector4d sigma = svd.singularValues();
  estimate->condition_number = sigma(0) / sigma(3);
}

}  // namespace

Estimate fit_affine(const Columns3& reference, const Columns3& measured,
                    const EstimateRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const AffineFrame frame(reference);
  const Eigen::Index n = reference.cols();

  Eigen::Matrix4d T_unweighted;
  const Theta closed_form = solve_affine_linear(frame, reference, measured, nullptr, &T_unweighted);
  Theta start = closed_form;
  Estimate estimate;
  estimate.summary.algorithm = "QR + NLopt LD_LBFGS";

  Eigen::Matrix4d T = T_unweighted;
  // (An automatic scale is set before the loss is first used; l2 has none.)
  LossFunction loss(request.loss,
                    request.robust() && !request.automatic_scale() ? request.loss_scale_nT : 1.0);
  if (request.robust()) {
    const bool automatic = request.automatic_scale();
    const double mean_total_nT = reference.colwise().norm().mean();
    Eigen::VectorXd weights(n);
    Eigen::VectorXd norms(n);
    // The scale of the residual norms at theta (the l2 fit's at the first step).
    const auto scale_at = [&](const Theta& theta) {
      affine_cost(frame, theta, reference, measured, LossFunction(Loss::kL2, 1.0), nullptr, nullptr,
                  &norms);
      return automatic_loss_scale(request.loss, norms, 3, mean_total_nT);
    };
    int steps = 0;
    bool settled = false;
    for (; steps < (automatic ? kMaxAutomaticIrlsSteps : kIrlsSteps); ++steps) {
      if (automatic) {
        const double scale = scale_at(start);
        settled = steps > 0 && scale_settled(loss.scale_nT(), scale);
        loss = LossFunction(request.loss, scale);
        if (settled) break;  // the scale of the refinement, estimated at its start
      }
      affine_cost(frame, start, reference, measured, loss, nullptr, &weights, nullptr);
      start = solve_affine_linear(frame, reference, measured, &weights, &T);
    }
    if (automatic && !settled) loss = LossFunction(request.loss, scale_at(start));
    estimate.summary.algorithm =
        "QR + " + std::to_string(steps) + (steps == 1 ? " IRLS step" : " IRLS steps") +
        (automatic ? " (loss scale re-estimated at each)" : "") + " + NLopt LD_LBFGS";
    estimate.loss_scale_nT = loss.scale_nT();
    estimate.loss_scale_auto = automatic;
  }
  estimate.summary.initial_cost =
      affine_cost(frame, closed_form, reference, measured, loss, nullptr, nullptr, nullptr);

  const double root_n = std::sqrt(static_cast<double>(n));
  const Preconditioner pre{start, T.inverse(), root_n};
  const double inverse_n = 1.0 / static_cast<double>(n);
  const Objective objective = [&](const double* u, double* gradient) {
    Theta grad;
    const double cost = affine_cost(frame, pre.theta(u), reference, measured, loss,
                                    gradient ? &grad : nullptr, nullptr, nullptr);
    if (gradient) {
      Eigen::Map<Theta> out(gradient);
      out = (root_n * inverse_n) * pre.T_inverse.transpose() * grad;
    }
    return cost * inverse_n;
  };
  LbfgsResult refined;
  if (request.refine) {
    refined = minimise_lbfgs(12, objective, request.max_evaluations);
  } else {
    refined.u.assign(12, 0.0);
    refined.value = objective(refined.u.data(), nullptr);
    refined.termination = "NOT_REFINED";
    refined.end_state = kNotRefinedEndState;
    refined.converged = true;
  }
  const Theta theta = pre.theta(refined.u.data());

  frame.to_affine(theta, &estimate.A, &estimate.b);
  // A near singular: the measured field hardly follows the reference (a dead axis, say).
  if (!(std::abs(estimate.A.determinant()) > kMinDeterminant)) {
    throw DataError("affine: the fitted A is singular (det " +
                    std::to_string(estimate.A.determinant()) +
                    "): the measured field does not follow the reference on every axis");
  }
  estimate.M = estimate.A.inverse();
  estimate.summary.termination = refined.termination;
  estimate.summary.end_state = refined.end_state;
  estimate.summary.converged = refined.converged;
  if (refined.runs > 1) estimate.summary.algorithm += ", then LD_SLSQP from its best point";
  estimate.summary.iterations = refined.evaluations;
  estimate.summary.final_cost = refined.value * static_cast<double>(n);
  if (request.with_statistics) {
    add_statistics(frame, reference, measured, loss, theta, T_unweighted, &estimate);
  }
  estimate.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return estimate;
}

}  // namespace rig::solver::internal
