// Cross-validation: genuine refits without the left-out readings.
#include <Eigen/Dense>
#include <algorithm>
#include <optional>
#include <string>

#include "affine.h"
#include "evaluate.h"
#include "streaming_qr.h"

namespace rig::solver::internal {
namespace {

// The request for a refit. A robust loss keeps the scale the full fit used (estimated or
// given): re-estimating it on n - 1 readings would change it by O(1/n), and a fixed scale keeps
// each refit one reweighting and one refinement. affine + l2: the closed form on the reduced set
// is exactly the refit's optimum (NLopt only polishes roundoff there), so it stops at the closed
// form.
// scalar: NLopt starts from the full-data solution, which is close to every reduced-set
// optimum, so each refit takes a few evaluations instead of a full algebraic start.
EstimateRequest refit_request(const Estimate& full, const FitOptions& options) {
  EstimateRequest request;
  request.loss = options.loss;
  if (request.robust()) request.loss_scale_nT = full.loss_scale_nT;
  request.max_evaluations = options.max_iterations;
  request.with_statistics = false;
  request.refine = !(on_affine_path(options.model) && options.loss == Loss::kL2);
  request.warm_start = options.model == Model::kScalar ? &full : nullptr;
  return request;
}

void record(const FitData& data, const std::vector<double>& cv_after, const std::string& method,
            FitResult* result) {
  ErrorAccumulator before;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    ReadingResult& out = result->readings[data.index[static_cast<std::size_t>(i)]];
    out.cv_after_nT = cv_after[static_cast<std::size_t>(i)];
    before.add(out.before_nT);
  }
  result->cross_validation = SetSummary{before.stats(), summarize(cv_after)};
  result->cross_validation_method = method;
}

// What one fold holds of the affine design, gathered in one pass over the fit set: the R
// factor of its rows [f 1 Fm^T] (f in the full set's frame), and the sums that give the
// spread of the references without it (about the full set's centre, so that the differences
// stay small).
struct AffineFold {
  explicit AffineFold(Eigen::Index rows) : qr(rows) {}
  StreamingQr<7> qr;
  Eigen::Index count = 0;
  Vec3 sum = Vec3::Zero();
  Mat3 scatter = Mat3::Zero();
};

// The refit of the affine l2 closed form without fold `left_out`, or nothing when that refit
// would be refused (too few attitudes, coplanar references, a singular A): the caller then
// takes the genuine refit, which says why.
std::optional<Estimate> affine_refit_without(const FitData& data, std::vector<AffineFold>& folds,
                                             const AffineFrame& frame, const Vec3& centre,
                                             Eigen::Index left_out) {
  const auto k = static_cast<Eigen::Index>(folds.size());
  // At least 4 distinct attitudes among the others, as estimate_model() requires.
  std::vector<Attitude> seen;
  for (std::size_t i = 0; i < data.index.size() && seen.size() < 4; ++i) {
    if (static_cast<Eigen::Index>(i) % k == left_out) continue;
    const Attitude a = data.readings->attitude(data.index[i]);
    if (std::find(seen.begin(), seen.end(), a) == seen.end()) seen.push_back(a);
  }
  if (seen.size() < 4) return std::nullopt;

  Eigen::Index count = 0;
  Vec3 sum = Vec3::Zero();
  Mat3 scatter = Mat3::Zero();
  StreamingQr<7> stack(7 * (k - 1));
  for (Eigen::Index g = 0; g < k; ++g) {
    if (g == left_out) continue;
    AffineFold& fold = folds[static_cast<std::size_t>(g)];
    count += fold.count;
    sum += fold.sum;
    scatter += fold.scatter;
    const StreamingQr<7>::Square R = fold.qr.R();
    for (int r = 0; r < 7; ++r) stack.add_row(R.row(r));
  }
  // The spread AffineFrame would find for the others' references.
  const Vec3 offset = sum / static_cast<double>(count);
  const Mat3 centred = scatter - static_cast<double>(count) * offset * offset.transpose();
  ReferenceSpread spread;
  spread.centre = centre + offset;
  spread.rms_nT = std::sqrt(std::max(0.0, centred.trace()) / static_cast<double>(count));
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(centred);
  const Vec3 lambda = eigen.eigenvalues().cwiseMax(0.0);
  spread.ratio = lambda(2) > 0 ? std::sqrt(lambda(0) / lambda(2)) : 0.0;
  if (spread.all_equal() || spread.coplanar()) return std::nullopt;

  const StreamingQr<7>::Square augmented = stack.R();
  const Eigen::Matrix4d R = augmented.topLeftCorner<4, 4>();
  const Theta theta =
      Eigen::ColPivHouseholderQR<Eigen::Matrix4d>(R).solve(augmented.topRightCorner<4, 3>());
  Estimate refit;
  frame.to_affine(theta, &refit.A, &refit.b);
  if (!(std::abs(refit.A.determinant()) > kMinDeterminant)) return std::nullopt;
  refit.M = refit.A.inverse();
  return refit;
}

// The shortcut of cross_validate() for affine l2 in k folds. Returns false (and changes
// nothing) when a fold's refit would be refused, so that the genuine refits report it.
bool cross_validate_affine_folds(const FitData& data, Eigen::Index k, const std::string& method,
                                 FitResult* result) {
  const AffineFrame frame(data.reference);  // the full fit made the same frame: it succeeds
  const Vec3 centre = data.reference.rowwise().mean();
  const Eigen::Index n = data.size();
  std::vector<AffineFold> folds;
  folds.reserve(static_cast<std::size_t>(k));
  for (Eigen::Index g = 0; g < k; ++g) folds.emplace_back(n / k + 1);
  StreamingQr<7>::Row row;
  for (Eigen::Index i = 0; i < n; ++i) {
    AffineFold& fold = folds[static_cast<std::size_t>(i % k)];
    row << frame.normalised(data.reference.col(i)).transpose(), 1.0,
        data.measured.col(i).transpose();
    fold.qr.add_row(row);
    const Vec3 d = data.reference.col(i) - centre;
    ++fold.count;
    fold.sum += d;
    fold.scatter.noalias() += d * d.transpose();
  }
  std::vector<double> cv_after(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < k; ++f) {
    const std::optional<Estimate> refit = affine_refit_without(data, folds, frame, centre, f);
    if (!refit) return false;
    for (Eigen::Index i = f; i < n; i += k) {
      const Vec3 corrected = correct(refit->M, refit->b, data.measured.col(i));
      cv_after[static_cast<std::size_t>(i)] = corrected.norm() - data.total(i);
    }
  }
  record(data, cv_after, method, result);
  return true;
}

std::string method_of(const FitData& data, const FitOptions& options) {
  const Eigen::Index n = data.size();
  if (n <= options.leave_one_out_max) return "leave-one-out";
  return std::to_string(std::min<Eigen::Index>(options.k_folds, n)) + "-fold";
}

}  // namespace

void cross_validate(const ReadingColumns& readings, const FitData& data, const Estimate& full,
                    const FitOptions& options, FitResult* result) {
  const Eigen::Index n = data.size();
  const bool k_fold =
      n > options.leave_one_out_max && std::min<Eigen::Index>(options.k_folds, n) > 1;
  if (k_fold && on_affine_path(options.model) && options.loss == Loss::kL2 &&
      cross_validate_affine_folds(data, std::min<Eigen::Index>(options.k_folds, n),
                                  method_of(data, options), result)) {
    return;
  }
  cross_validate_by_refits(readings, data, full, options, result);
}

void cross_validate_by_refits(const ReadingColumns& readings, const FitData& data,
                              const Estimate& full, const FitOptions& options, FitResult* result) {
  const Eigen::Index n = data.size();
  const bool leave_one_out = n <= options.leave_one_out_max;
  const Eigen::Index folds = leave_one_out ? n : std::min<Eigen::Index>(options.k_folds, n);
  const std::string method = leave_one_out ? "leave-one-out" : std::to_string(folds) + "-fold";
  const EstimateRequest request = refit_request(full, options);

  std::vector<double> cv_after(static_cast<std::size_t>(n));
  std::vector<char> keep(static_cast<std::size_t>(n));
  FitData fold_data;  // one buffer for every fold
  for (Eigen::Index fold = 0; fold < folds; ++fold) {
    for (Eigen::Index i = 0; i < n; ++i) keep[static_cast<std::size_t>(i)] = i % folds != fold;
    Estimate refit;
    try {
      subset_into(data, keep, &fold_data);
      refit = estimate_model(options.model, fold_data, request);
    } catch (const DataError& error) {
      const std::string left_out =
          leave_one_out
              ? "reading '" +
                    std::string(readings.label(data.index[static_cast<std::size_t>(fold)])) + "'"
              : "fold " + std::to_string(fold + 1);
      result->warnings.push_back("cross-validation (" + method + ") skipped: without " + left_out +
                                 " the model cannot be fit: " + error.what());
      return;
    }
    for (Eigen::Index i = fold; i < n; i += folds) {
      const Vec3 corrected = correct(refit.M, refit.b, data.measured.col(i));
      cv_after[static_cast<std::size_t>(i)] = corrected.norm() - data.total(i);
    }
  }

  record(data, cv_after, method, result);
}

}  // namespace rig::solver::internal
