// The paper's 12-parameter model (eq. 15): Fm = A F + b, A = K C, b = (K + I) Fc.
//
// Internally the reference is centred and scaled, f = (F - F0) / s (F0 the mean reference,
// s the RMS distance from it), so that the design [f 1] has unit-scale, orthogonal blocks and
// the unknowns Theta = [A_c^T; c^T] (4x3, Fm = A_c f + c) are well conditioned:
// A = A_c / s, b = c - A F0.
#pragma once

#include <Eigen/Core>

#include "estimate.h"

namespace rig::solver::internal {

using Theta = Eigen::Matrix<double, 4, 3>;

// Below this ratio of the smallest to the largest singular value of the centred references,
// the references are treated as coplanar. A single-axis rotation (a circle of directions) with
// 10 nT noise on a 50 000 nT field gives ~2e-4; a usable cover gives > 0.05. Shared by the
// affine fit and the attitude model's refusal (attitude.cpp), so that both refuse alike.
inline constexpr double kCoplanarRatio = 1e-3;
// References whose RMS distance from their mean is below this fraction of the mean's length
// are all one vector: the difference is roundoff (a rotation about the field computed in
// double precision leaves ~1e-16 relative), not a direction the data measured.
inline constexpr double kSameReferenceRelative = 1e-9;

// |det A| below this (A ~ I for a working sensor) means A cannot be inverted for correction.
inline constexpr double kMinDeterminant = 1e-6;

// How the centred references F_i - F0 spread: their RMS length and the ratio of the smallest
// to the largest singular value, with the unit normal of their best-fit plane (the singular
// vector of the smallest).
struct ReferenceSpread {
  Vec3 centre = Vec3::Zero();
  double rms_nT = 0;
  double ratio = 0;
  Vec3 normal = Vec3::UnitZ();

  bool all_equal() const { return !(rms_nT > kSameReferenceRelative * centre.norm()); }
  bool coplanar() const { return ratio < kCoplanarRatio; }
};
ReferenceSpread reference_spread(const Columns3& reference);

class AffineFrame {
 public:
  // Throws DataError when the references are all equal or nearly coplanar (the design [F 1]
  // is then rank-deficient: every fit of A and b along the plane's normal is as good as any
  // other).
  explicit AffineFrame(const Columns3& reference);

  Vec3 normalised(const Eigen::Ref<const Vec3>& reference) const {
    return (reference - centre_) * inverse_scale_;
  }
  void to_affine(const Theta& theta, Mat3* A, Vec3* b) const;
  Theta from_affine(const Mat3& A, const Vec3& b) const;
  // The map from Theta's column [A_c row; c] to [A row; b] (the same for all three rows).
  Eigen::Matrix4d to_affine_jacobian() const;
  // [F^T 1] = [f^T 1] G: the uncentred design from the centred one.
  Eigen::Matrix4d uncentring() const;

 private:
  Vec3 centre_ = Vec3::Zero();
  double scale_ = 1;
  double inverse_scale_ = 1;
};

// Weighted linear least squares of Fm on [f 1] by Householder QR, streamed (never the
// normal equations). weights may be null (all 1). *T receives R, sqrt(W) [f 1] = Q R, so
// that T^T T is the Gauss-Newton Hessian / 2 used as the preconditioner.
Theta solve_affine_linear(const AffineFrame& frame, const Columns3& reference,
                          const Columns3& measured, const Eigen::VectorXd* weights,
                          Eigen::Matrix4d* T);

// Sum over readings of rho(|A_c f + c - Fm|^2), nT^2. Optionally its gradient in Theta,
// the IRLS weights rho'(s) and the residual norms. O(n), no allocation.
double affine_cost(const AffineFrame& frame, const Theta& theta, const Columns3& reference,
                   const Columns3& measured, const LossFunction& loss, Theta* gradient,
                   Eigen::VectorXd* weights, Eigen::VectorXd* residual_norms);

// Closed form, IRLS for robust losses, NLopt LD_LBFGS refinement; statistics on request.
Estimate fit_affine(const Columns3& reference, const Columns3& measured,
                    const EstimateRequest& request);

}  // namespace rig::solver::internal
