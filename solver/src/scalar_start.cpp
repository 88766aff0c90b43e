// Checks and the algebraic start of the scalar model.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>

#include "scalar.h"
#include "streaming_qr.h"

namespace rig::solver::internal {
namespace {

// Below this ratio of the smallest to the largest singular value of the centred measured
// vectors, the readings are treated as lying in one plane. Rotations about a single axis with
// 10 nT noise give ~2e-4; tilts of +-20 degrees about a second axis give > 0.1.
constexpr double kPlanarRatio = 1e-2;

std::string format_g(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

void check_not_planar(const Columns3& measured) {
  const Vec3 centre = measured.rowwise().mean();
  Mat3 scatter = Mat3::Zero();
  for (Eigen::Index i = 0; i < measured.cols(); ++i) {
    const Vec3 d = measured.col(i) - centre;
    scatter.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(scatter, Eigen::EigenvaluesOnly);
  const Vec3 lambda = eigen.eigenvalues().cwiseMax(0.0);
  const double ratio = lambda(2) > 0 ? std::sqrt(lambda(0) / lambda(2)) : 0.0;
  if (ratio < kPlanarRatio) {
    throw DataError(
        "scalar: the measured vectors lie in one plane (rotations about a single axis; "
        "smallest/largest singular value of the centred measurements = " +
        format_g(ratio) +
        ", below 1e-2): the attitude-independent model needs attitudes spread over the sphere");
  }
}

void algebraic_ellipsoid_start(const Columns3& measured, const Column& total, Mat3* M, Vec3* b) {
  // Work on y = (Fm - m) / s (m the mean, s the RMS spread) so that the quadric's monomials
  // are all of order 1 and the 10-column design is well conditioned.
  const Eigen::Index n = measured.cols();
  const Vec3 m = measured.rowwise().mean();
  const double s = std::sqrt((measured.colwise() - m).squaredNorm() / static_cast<double>(n));
  // min |D w| with |w| = 1 over the rows of D = [y1^2 y2^2 y3^2 2y1y2 2y1y3 2y2y3 y1 y2 y3 1]:
  // the last right singular vector of D, taken from the small R of its (streamed) QR, as the
  // singular values and right vectors of D and R are the same. With 9 readings R's last row
  // is zero, which keeps the 10th (zero) singular value.
  StreamingQr<10> qr(measured.cols());
  StreamingQr<10>::Row row;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 y = (measured.col(i) - m) / s;
    row << y(0) * y(0), y(1) * y(1), y(2) * y(2), 2 * y(0) * y(1), 2 * y(0) * y(2), 2 * y(1) * y(2),
        y(0), y(1), y(2), 1.0;
    qr.add_row(row);
  }
  const Eigen::Matrix<double, 10, 10> R = qr.R();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 10, 10>> svd(R, Eigen::ComputeFullV);
  Eigen::Matrix<double, 10, 1> w = svd.matrixV().col(9);

  Mat3 Q;
  Q << w(0), w(3), w(4), w(3), w(1), w(5), w(4), w(5), w(2);
  if (Q.trace() < 0) {  // the singular vector's sign is arbitrary
    Q = -Q;
    w = -w;
  }
  const Vec3 p = w.segment<3>(6);
  const double c = w(9);
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(Q, Eigen::EigenvaluesOnly);
  if (!(eigen.eigenvalues()(0) > 0)) {
    throw DataError(
        "scalar: the algebraic fit of the measurements is not an ellipsoid (its quadric is not "
        "positive definite); the attitudes do not cover the sphere well enough");
  }
  const Vec3 y0 = -0.5 * Q.ldlt().solve(p);
  const double k = y0.dot(Q * y0) - c;  // (y - y0)^T Q (y - y0) = k on the fitted surface
  if (!(k > 0)) {
    throw DataError(
        "scalar: the algebraic fit of the measurements is an empty ellipsoid; "
        "the attitudes do not cover the sphere well enough");
  }
  *b = m + s * y0;
  // Unit-sphere form in Fm: (Fm - b)^T Q1 (Fm - b) = 1, Q1 = Q / (s^2 k); then the scale
  // kappa that best matches |F|^2 in least squares.
  const Mat3 Q1 = Q / (s * s * k);
  double num = 0;
  double den = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 v = measured.col(i) - *b;
    const double q = v.dot(Q1 * v);
    num += q * total(i) * total(i);
    den += q * q;
  }
  const Mat3 MtM = (num / den) * Q1;
  const Eigen::LLT<Mat3> llt(MtM);
  if (llt.info() != Eigen::Success) {
    throw DataError(
        "scalar: the algebraic start is not positive definite; the attitudes do "
        "not cover the sphere well enough");
  }
  *M = llt.matrixU();  // MtM = U^T U with U upper triangular
}

}  // namespace rig::solver::internal
