// The attitude-independent model: only |F| is known, so fit M (upper triangular) and b with
// |M (Fm - b)| = |F|. M is determined only up to a rotation (any R M fits as well); the upper
// triangular form is the convention that fixes it, and M^T M and b are what the data determine.
//
// Unknowns x = [M11 M12 M13 M22 M23 M33, b1/s b2/s b3/s] with s the mean |F|, so that every
// unknown moves the residuals by about s nT per unit.
#pragma once

#include <Eigen/Core>
#include <array>

#include "estimate.h"

namespace rig::solver::internal {

using ScalarParams = Eigen::Matrix<double, 9, 1>;

// The indices (row, column) of M's unknowns in x.
inline constexpr std::array<std::array<int, 2>, 6> kUpperEntries{
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};

ScalarParams pack_scalar(const Mat3& M, const Vec3& b, double scale_nT);
void unpack_scalar(const ScalarParams& x, double scale_nT, Mat3* M, Vec3* b);

// Throws DataError when the centred measured vectors lie in a plane (rotations about one
// axis only): an ellipsoid is not determined by a planar ellipse.
void check_not_planar(const Columns3& measured);

// The algebraic ellipsoid start: fits the quadric Fm^T Q Fm + p^T Fm + c = 0 by least squares
// (QR, then SVD of R), then b = -Q^-1 p / 2 and M^T M = kappa Q with kappa the least-squares
// scale to |F|^2, M the (upper) Cholesky factor. Throws DataError when the quadric is not an
// ellipsoid (Q not positive definite).
void algebraic_ellipsoid_start(const Columns3& measured, const Column& total, Mat3* M, Vec3* b);

// Sum over readings of rho((|M (Fm - b)| - |F|)^2), nT^2, with optional gradient in x,
// IRLS weights and signed residuals. O(n), no allocation.
double scalar_cost(const ScalarParams& x, double scale_nT, const Columns3& measured,
                   const Column& total, const LossFunction& loss, ScalarParams* gradient,
                   Eigen::VectorXd* weights, Eigen::VectorXd* residuals);

// Fraction of the 20 faces of an icosahedron (equal-area cells of the sphere) that the
// directions of Fm - b fall into.
double sphere_coverage(const Columns3& measured, const Vec3& b);

// The cells of sphere_coverage, filled one direction at a time; once every cell is hit, more
// directions change nothing (a spread set of 10^6 readings fills them within the first hundred).
inline constexpr int kCoverageCells = 20;
class CoverageCells {
 public:
  void add(const Vec3& direction);
  bool full() const { return count_ == kCoverageCells; }
  double share() const { return static_cast<double>(count_) / kCoverageCells; }

 private:
  std::array<bool, kCoverageCells> hit_{};
  int count_ = 0;
};

// Algebraic start (or request.warm_start) and NLopt LD_LBFGS refinement.
Estimate fit_scalar(const Columns3& measured, const Column& total, const EstimateRequest& request);

}  // namespace rig::solver::internal
