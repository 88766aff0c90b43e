// fit(): validates, gathers the fit set, fits the model, evaluates, flags outliers and
// cross-validates. The models themselves are in affine*.cpp and scalar*.cpp.
#include "rig/solver/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "evaluate.h"
#include "fit_data.h"
#include "scalar.h"

namespace rig::solver {
namespace {

using internal::Estimate;
using internal::FitData;

// scalar: warn below this sphere coverage (half of the 20 icosahedron cells).
constexpr double kCoverageWarning = 0.5;

std::string format_g4(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

// The robust per-axis scale of the fit residuals (loss.h robust_sigma(), the one the automatic
// loss scale is made from): affine, median |r| / sqrt(chi2_3 median) (r the 3-vector
// A F + b - Fm); scalar, 1.4826 median |e| (e = |F^| - |F|, centred by the fit). A fit reading
// is an outlier when |r| (or |e|) exceeds outlier_threshold scales.
void flag_outliers(const FitData& data, const Estimate& estimate, Model model, double threshold,
                   FitResult* result) {
  const Eigen::VectorXd magnitude = estimate.residual_nT.cwiseAbs();
  if (magnitude.size() == 0) return;
  const double sigma = internal::robust_sigma(magnitude, internal::on_affine_path(model) ? 3 : 1);
  if (!(sigma > 0)) return;
  for (Eigen::Index i = 0; i < magnitude.size(); ++i) {
    if (magnitude(i) <= threshold * sigma) continue;
    ReadingResult& out = result->readings[data.index[static_cast<std::size_t>(i)]];
    out.outlier = true;
    result->outliers.push_back(out.label);
  }
}

// Paper eq. 15: A = K C and b = (K + I) Fc, so K = A C^-1 and Fc = (K + I)^-1 b.
Decomposition decompose(const Mat3& A, const Vec3& b, const std::optional<Mat3>& C,
                        std::vector<std::string>* warnings) {
  Decomposition d;
  d.orthogonality_given = C.has_value();
  d.C = C.value_or(Mat3::Identity());
  d.K = A * d.C.inverse();
  const Eigen::FullPivLU<Mat3> lu(d.K + Mat3::Identity());
  if (lu.isInvertible()) {
    d.Fc = lu.solve(b);
  } else {
    warnings->push_back("decomposition: K + I is singular; Fc is not determined");
  }
  return d;
}

void add_model_warnings(const FitOptions& options, const FitData& data, FitResult* result) {
  if (result->condition_number > options.condition_warning) {
    result->warnings.push_back(
        "poorly conditioned: the condition number of the normalised design is " +
        format_g4(result->condition_number) + " (above " + format_g4(options.condition_warning) +
        "); spread the attitudes more widely");
  }
  const bool affine = internal::on_affine_path(options.model);
  const Eigen::Index unknowns = affine ? 12 : 9;
  const Eigen::Index equations = affine ? 3 * data.size() : data.size();
  if (equations <= unknowns) {
    result->warnings.push_back("no residual degrees of freedom (" + std::to_string(equations) +
                               " equations, " + std::to_string(unknowns) +
                               " unknowns): standard errors are reported as 0");
  }
  if (result->sphere_coverage && *result->sphere_coverage < kCoverageWarning) {
    result->warnings.push_back(
        "the measured directions fall in only " +
        std::to_string(static_cast<int>(std::lround(*result->sphere_coverage * 20))) +
        " of 20 equal-area cells of the sphere: M and b may be poorly determined; spread the "
        "attitudes more widely");
  }
  if (options.model == Model::kScalar && options.orthogonality) {
    result->warnings.push_back("the orthogonality matrix C is used by the affine model only");
  }
}

// Attitude and orthogonality need what a ReadingPair cannot carry (the rotations, the scans).
void refuse_own_entry_point(Model model) {
  if (model == Model::kAttitude) {
    throw std::invalid_argument(
        "fit(): model attitude needs the attitudes' rotations and the lab field: use "
        "fit_attitude()");
  }
  if (model == Model::kOrthogonality) {
    throw std::invalid_argument(
        "fit(): model orthogonality is fitted from plane scans: use fit_orthogonality()");
  }
}

}  // namespace

// A reading far outside any physical field (1e308 nT, say) can drive the cost to infinity while
// the parameters stay finite but meaningless: neither is a fit.
void refuse_non_finite(const Estimate& estimate) {
  const bool finite = std::isfinite(estimate.summary.final_cost) && estimate.M.allFinite() &&
                      estimate.b.allFinite() && estimate.A.allFinite();
  if (!finite) {
    throw DataError("the solver ended with a non-finite cost or correction (" +
                    estimate.summary.termination +
                    "): some reading is far outside any physical field; check the data");
  }
}

Vec3 correct(const Mat3& M, const Vec3& b, const Vec3& measured_nT) {
  return M * (measured_nT - b);
}

FitResult internal::fit_gathered(const ReadingColumns& readings, const FitData& data,
                                 const FitOptions& options) {
  internal::EstimateRequest request;
  request.loss = options.loss;
  request.loss_scale_nT = options.loss_scale_nT;
  request.max_evaluations = options.max_iterations;
  const Estimate estimate = internal::estimate_model(options.model, data, request);
  refuse_non_finite(estimate);

  FitResult result;
  result.model = options.model;
  result.loss = options.loss;
  result.loss_scale_nT = estimate.loss_scale_nT;
  result.loss_scale_auto = estimate.loss_scale_auto;
  result.M = estimate.M;
  result.b = estimate.b;
  result.parameters = estimate.parameters;
  if (estimate.covariance.size() > 0) result.covariance = estimate.covariance;
  result.condition_number = estimate.condition_number;
  result.summary = estimate.summary;
  if (internal::on_affine_path(options.model)) {
    result.A = estimate.A;
    result.decomposition =
        decompose(estimate.A, estimate.b, options.orthogonality, &result.warnings);
  } else {
    result.sphere_coverage = internal::sphere_coverage(data.measured, estimate.b);
  }
  add_model_warnings(options, data, &result);

  internal::evaluate_readings(readings, estimate.M, estimate.b, &result);
  flag_outliers(data, estimate, options.model, options.outlier_threshold, &result);
  if (options.cross_validate) internal::cross_validate(readings, data, estimate, options, &result);
  return result;
}

FitResult fit(const std::vector<ReadingPair>& readings, const FitOptions& options) {
  return fit(ReadingColumns(readings), options);
}

FitResult fit(const ReadingColumns& readings, const FitOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  refuse_own_entry_point(options.model);
  std::string error;
  if (!options.is_valid(&error)) throw std::invalid_argument("invalid fit options: " + error);

  FitResult result =
      internal::fit_gathered(readings, internal::gather_fit_data(readings, options.model), options);
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace rig::solver
