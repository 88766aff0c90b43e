// Fitting the compensation models, after ceres' Solver::Options / Solver::Summary.
//
//   affine: the paper's 12-parameter model (eq. 15) Fm = A F + b, solved by closed-form linear
//           least squares (QR) and refined with NLopt (LD_LBFGS, analytic gradient) so that the
//           robust losses share the one path.
//   scalar: attitude-independent: M upper triangular and b with |M (Fm - b)| = |F|, from an
//           algebraic ellipsoid least-squares start refined with NLopt.
//
// Either way the correction applied to a later reading is F^ = M (Fm - b) (M = A^-1 for affine).
#pragma once

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/reading.h"
#include "rig/solver/statistics.h"

namespace rig::solver {

enum class Model { kAffine, kScalar };
enum class Loss { kL2, kHuber, kCauchy };

std::string_view to_string(Model model);
std::string_view to_string(Loss loss);
std::optional<Model> model_from_string(std::string_view text);
std::optional<Loss> loss_from_string(std::string_view text);

// Raised when the data cannot determine the model (too few attitudes, coplanar references,
// single-plane rotations, ...). The message says which and why; the user can fix it.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FitOptions {
  Model model = Model::kAffine;
  Loss loss = Loss::kL2;
  // Scale of the robust loss in nT: residuals below it count quadratically. Unused for l2.
  double loss_scale_nT = 100.0;
  // A reading is an outlier when its residual exceeds this many robust scales (1.4826 MAD).
  // Exactly: affine, |A F + b - Fm| > threshold * sigma with the per-axis sigma
  // = median_i |A F_i + b - Fm_i| / sqrt(2.366) (2.366 the median of chi-square with 3 degrees
  // of freedom; for Gaussian residuals this is the sigma 1.4826 MAD estimates on one axis);
  // scalar, |e| > threshold * 1.4826 median_i |e_i|, e = |F^| - |F|. Fit readings only.
  double outlier_threshold = 4.0;
  // Non-orthogonality matrix C of the sensor (paper eq. 4); identity when unknown.
  std::optional<Mat3> orthogonality;
  // Cross-validation: leave-one-out up to this many fit readings, k-fold above.
  bool cross_validate = true;
  int leave_one_out_max = 2000;
  int k_folds = 10;
  // Warn when the design's condition number exceeds this.
  double condition_warning = 1e3;
  int max_iterations = 500;

  // ceres-style: false with a reason when the options are unusable.
  bool is_valid(std::string* error) const;
};

struct SolverSummary {
  std::string algorithm;    // e.g. "QR + NLopt LD_LBFGS"
  std::string termination;  // NLopt result, e.g. "FTOL_REACHED"
  int iterations = 0;       // objective evaluations of the refinement
  // sum_i rho(s_i), nT^2: at the closed-form (affine) or algebraic (scalar) start, before any
  // IRLS steps; and at the solution.
  double initial_cost = 0;
  double final_cost = 0;
  double seconds = 0;  // steady-clock time of the whole fit(), cross-validation included
};

struct Parameter {
  std::string name;  // "A11".."A33", "b1".."b3" (affine); "M11".., "b1".. (scalar)
  double value = 0;
  double std_error = 0;  // from the Jacobian at the solution, scaled by the residual variance
};

// The paper's decomposition (eq. 15): A = K C, b = (K + I) Fc.
struct Decomposition {
  Mat3 C = Mat3::Identity();
  Mat3 K = Mat3::Identity();
  Vec3 Fc = Vec3::Zero();
  bool orthogonality_given = false;
};

struct ReadingResult {
  std::string label;
  ReadingSet set = ReadingSet::kFit;
  double before_nT = 0;                    // |Fm| - |F|
  double after_nT = 0;                     // |F^| - |F|
  std::optional<double> cv_after_nT;       // after error when this reading was left out
  std::optional<Vec3> vector_residual_nT;  // F^ - F where F is a vector
  bool outlier = false;
};

struct FitResult {
  Model model = Model::kAffine;
  Loss loss = Loss::kL2;
  double loss_scale_nT = 0;

  Mat3 A = Mat3::Identity();  // affine only (identity for scalar): Fm = A F + b
  Mat3 M = Mat3::Identity();  // correction: F^ = M (Fm - b)
  Vec3 b = Vec3::Zero();
  std::optional<Decomposition> decomposition;  // affine only

  std::vector<Parameter> parameters;
  // affine: of the design [F 1] (n x 4) with every column scaled to unit norm; scalar: of the
  // Jacobian at the solution (n x 9) with unit-norm columns. sigma_max / sigma_min.
  double condition_number = 0;
  // scalar only: fraction of the sphere the measured directions cover, 0..1: the share of the
  // 20 (equal-area) faces of an icosahedron that the directions of Fm - b fall into.
  std::optional<double> sphere_coverage;

  std::vector<ReadingResult> readings;
  SetSummary fit_set;
  std::optional<SetSummary> test_set;
  std::optional<SetSummary> cross_validation;
  std::string cross_validation_method;  // "leave-one-out" or "10-fold"

  std::vector<std::string> outliers;  // labels
  std::vector<std::string> warnings;  // human-readable
  SolverSummary summary;
};

// Fits `options.model` to the readings of set `fit`; evaluates every reading.
// Throws DataError when the data cannot determine the model, std::invalid_argument on
// invalid options.
FitResult fit(const std::vector<ReadingPair>& readings, const FitOptions& options);

// F^ = M (Fm - b).
Vec3 correct(const Mat3& M, const Vec3& b, const Vec3& measured_nT);

}  // namespace rig::solver
