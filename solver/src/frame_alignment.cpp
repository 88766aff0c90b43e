// frame_alignment(): the rotation closest to A (the orthogonal polar factor) and its angle.
//
// With A = U S V^T, Q = U V^T minimises |A - Q| (Frobenius) over orthogonal Q, and A = P Q with
// P = U S U^T symmetric positive definite. When det(U V^T) < 0 (A contains a reflection: a
// channel wired backwards), the rotation closest to A flips the singular direction of the
// smallest singular value (Kabsch): Q = U diag(1, 1, -1) V^T.
//
// For the attitude model A = S C Q0 (fit.h): with S diagonal and C = I, P = S and Q = Q0
// exactly; a non-orthogonal C adds its antisymmetric part to Q, about half of the
// non-orthogonality angles.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "angles.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using internal::kDeg;
// |Q - Q^T| = 2 sin(angle) below this: the angle is below ~1e-12 rad, roundoff of an identity.
constexpr double kNoRotation = 1e-12;

Mat3 closest_rotation(const Mat3& A) {
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  // Singular values come sorted decreasing: column 2 is the smallest.
  if ((U * V.transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

// Q = cos t I + sin t [a]x + (1 - cos t) a a^T. Up to 90 degrees the skew part 2 sin t a gives
// the axis with full precision; beyond, sin t shrinks towards 180 and the symmetric part
// (Q + Q^T) / 2 - cos t I = (1 - cos t) a a^T gives it instead, its sign from the skew part
// (sin t > 0 on (0, 180); at exactly 180 both signs are the same rotation).
Vec3 rotation_axis(const Mat3& Q, const Vec3& skew, double cos_angle) {
  if (cos_angle >= 0) {
    return skew.norm() < kNoRotation ? Vec3::UnitZ() : Vec3(skew.normalized());
  }
  const Mat3 outer = ((Q + Q.transpose()) / 2 - cos_angle * Mat3::Identity()) / (1 - cos_angle);
  Eigen::Index k = 0;
  outer.diagonal().maxCoeff(&k);
  Vec3 axis = outer.col(k).normalized();
  if (axis.dot(skew) < 0) axis = -axis;
  return axis;
}

}  // namespace

FrameAlignment frame_alignment(const Mat3& A) {
  if (!A.allFinite()) throw std::invalid_argument("frame_alignment(): A is not finite");
  FrameAlignment frame;
  frame.rotation = closest_rotation(A);
  const Mat3& Q = frame.rotation;
  const Vec3 skew(Q(2, 1) - Q(1, 2), Q(0, 2) - Q(2, 0), Q(1, 0) - Q(0, 1));  // 2 sin t a
  const double cos_angle = std::clamp((Q.trace() - 1) / 2, -1.0, 1.0);
  // acos((tr Q - 1) / 2), through atan2 of sine and cosine: the same angle, without acos'
  // loss of precision near 0 and 180 degrees.
  frame.angle_deg = std::atan2(skew.norm() / 2, cos_angle) * kDeg;
  frame.axis = rotation_axis(Q, skew, cos_angle);
  return frame;
}

}  // namespace rig::solver
