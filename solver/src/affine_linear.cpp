// The linear algebra of the affine model: the normalised frame, the QR solve and the cost.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>

#include "affine.h"
#include "streaming_qr.h"

namespace rig::solver::internal {

ReferenceSpread reference_spread(const Columns3& reference) {
  ReferenceSpread spread;
  const double n = static_cast<double>(reference.cols());
  if (reference.cols() == 0) return spread;
  spread.centre = reference.rowwise().mean();
  Mat3 scatter = Mat3::Zero();
  for (Eigen::Index i = 0; i < reference.cols(); ++i) {
    const Vec3 d = reference.col(i) - spread.centre;
    scatter.noalias() += d * d.transpose();
  }
  spread.rms_nT = std::sqrt(scatter.trace() / n);
  // Singular values of the centred references are the square roots of the scatter's
  // eigenvalues; at the 1e-3 threshold the squaring costs nothing in double precision.
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(scatter);
  const Vec3 lambda = eigen.eigenvalues().cwiseMax(0.0);
  spread.ratio = lambda(2) > 0 ? std::sqrt(lambda(0) / lambda(2)) : 0.0;
  spread.normal = eigen.eigenvectors().col(0);
  return spread;
}

AffineFrame::AffineFrame(const Columns3& reference) {
  const ReferenceSpread spread = reference_spread(reference);
  if (spread.all_equal()) {
    throw DataError("affine: all reference vectors are equal; the model needs distinct attitudes");
  }
  centre_ = spread.centre;
  scale_ = spread.rms_nT;
  inverse_scale_ = 1.0 / scale_;
  if (spread.coplanar()) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", spread.ratio);
    throw DataError(
        std::string("affine: the reference directions are nearly coplanar (smallest/largest "
                    "singular value of the centred references = ") +
        text +
        ", below 1e-3): A and b are not determined; add attitudes that tilt out of "
        "that plane");
  }
}

void AffineFrame::to_affine(const Theta& theta, Mat3* A, Vec3* b) const {
  *A = theta.topRows<3>().transpose() * inverse_scale_;
  *b = theta.row(3).transpose() - *A * centre_;
}

Theta AffineFrame::from_affine(const Mat3& A, const Vec3& b) const {
  Theta theta;
  theta.topRows<3>() = (A * scale_).transpose();
  theta.row(3) = (b + A * centre_).transpose();
  return theta;
}

Eigen::Matrix4d AffineFrame::to_affine_jacobian() const {
  // [A_j1 A_j2 A_j3 b_j] = L [Ac_j1 Ac_j2 Ac_j3 c_j]: A = A_c / s, b = c - A_c F0 / s.
  Eigen::Matrix4d L = Eigen::Matrix4d::Zero();
  L.topLeftCorner<3, 3>() = Mat3::Identity() * inverse_scale_;
  L.block<1, 3>(3, 0) = -centre_.transpose() * inverse_scale_;
  L(3, 3) = 1;
  return L;
}

Eigen::Matrix4d AffineFrame::uncentring() const {
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  G.topLeftCorner<3, 3>() = Mat3::Identity() * scale_;
  G.block<1, 3>(3, 0) = centre_.transpose();
  G(3, 3) = 1;
  return G;
}

Theta solve_affine_linear(const AffineFrame& frame, const Columns3& reference,
                          const Columns3& measured, const Eigen::VectorXd* weights,
                          Eigen::Matrix4d* T) {
  // QR of the augmented [sqrt(W) [f 1] | sqrt(W) Fm^T] = Q [[R, z], [0, *]]: the least-squares
  // Theta solves R Theta = z (R 4x4, z 4x3).
  StreamingQr<7> qr(reference.cols());
  StreamingQr<7>::Row row;
  for (Eigen::Index i = 0; i < reference.cols(); ++i) {
    const double root_w = weights ? std::sqrt((*weights)(i)) : 1.0;
    row << frame.normalised(reference.col(i)).transpose(), 1.0, measured.col(i).transpose();
    qr.add_row(root_w * row);
  }
  const StreamingQr<7>::Square augmented = qr.R();
  const Eigen::Matrix4d R = augmented.topLeftCorner<4, 4>();
  if (T) *T = R;
  // The references passed the coplanarity check, so R is well conditioned; column pivoting
  // on the small R guards the remaining cases.
  return Eigen::ColPivHouseholderQR<Eigen::Matrix4d>(R).solve(augmented.topRightCorner<4, 3>());
}

double affine_cost(const AffineFrame& frame, const Theta& theta, const Columns3& reference,
                   const Columns3& measured, const LossFunction& loss, Theta* gradient,
                   Eigen::VectorXd* weights, Eigen::VectorXd* residual_norms) {
  const Mat3 Ac = theta.topRows<3>().transpose();
  const Vec3 c = theta.row(3).transpose();
  Mat3 grad_A = Mat3::Zero();
  Vec3 grad_c = Vec3::Zero();
  double cost = 0;
  for (Eigen::Index i = 0; i < reference.cols(); ++i) {
    const Vec3 f = frame.normalised(reference.col(i));
    const Vec3 r = Ac * f + c - measured.col(i);
    const double s = r.squaredNorm();
    cost += loss.rho(s);
    if (gradient || weights) {
      const double w = loss.weight(s);
      if (weights) (*weights)(i) = w;
      if (gradient) {
        // d rho(|r|^2) / d r = 2 rho'(s) r; r is linear in A_c (through f) and c.
        grad_A.noalias() += (2.0 * w) * r * f.transpose();
        grad_c += (2.0 * w) * r;
      }
    }
    if (residual_norms) (*residual_norms)(i) = std::sqrt(s);
  }
  if (gradient) {
    gradient->topRows<3>() = grad_A.transpose();
    gradient->row(3) = grad_c.transpose();
  }
  return cost;
}

}  // namespace rig::solver::internal
