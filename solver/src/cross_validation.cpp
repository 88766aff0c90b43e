// Cross-validation: genuine refits without the left-out readings.
#include <algorithm>
#include <string>

#include "evaluate.h"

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

}  // namespace

void cross_validate(const std::vector<ReadingPair>& readings, const FitData& data,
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
              ? "reading '" + readings[data.index[static_cast<std::size_t>(fold)]].label + "'"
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

  std::vector<double> before;
  before.reserve(cv_after.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    ReadingResult& out = result->readings[data.index[static_cast<std::size_t>(i)]];
    out.cv_after_nT = cv_after[static_cast<std::size_t>(i)];
    before.push_back(out.before_nT);
  }
  result->cross_validation = SetSummary{summarize(before), summarize(cv_after)};
  result->cross_validation_method = method;
}

}  // namespace rig::solver::internal
