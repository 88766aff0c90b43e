// The fit set gathered into contiguous columns, once, for the O(n) loops of the models.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "estimate.h"
#include "rig/solver/fit.h"

namespace rig::solver::internal {

// The models fitted on the affine path (reference vectors, 12 unknowns): affine, and attitude,
// whose references are made from the lab field (fit_attitude()). Every model test in the
// solver's internals goes through this, so that attitude behaves as affine everywhere.
inline bool on_affine_path(Model model) {
  return model == Model::kAffine || model == Model::kAttitude;
}

struct FitData {
  const std::vector<ReadingPair>* readings = nullptr;  // the caller's, for the attitudes
  std::vector<std::size_t> index;                      // position of each column in *readings
  Eigen::Matrix3Xd reference;                          // F, nT (affine only; empty for scalar)
  Eigen::Matrix3Xd measured;                           // Fm, nT
  Eigen::VectorXd total;                               // |F|, nT

  Eigen::Index size() const { return measured.cols(); }
};

// The readings of set `fit`. Throws DataError for non-finite values, an empty fit set, and
// (affine path) fit readings without a reference vector.
FitData gather_fit_data(const std::vector<ReadingPair>& readings, Model model);

// The columns whose keep[i] is true.
FitData subset(const FitData& data, const std::vector<char>& keep);
// The same into `out`, whose storage is reused when it is large enough: cross-validation's
// folds are all about the same size, and on a VM each fresh page of a new fold costs a fault
// (they were most of a 10-fold cross-validation of 10^5 readings).
void subset_into(const FitData& data, const std::vector<char>& keep, FitData* out);

// Distinct attitudes (equal (phi, gamma, theta) triples count once), counted up to `limit`.
int count_distinct_attitudes(const FitData& data, int limit);

// Checks what the model needs (affine path: 4 distinct attitudes) and fits it. The model is
// affine, attitude or scalar (fit() refuses the others).
Estimate estimate_model(Model model, const FitData& data, const EstimateRequest& request);

// fit() after its checks, shared with fit_attitude(): fits options.model (affine path or
// scalar) to `data`, gathered from `readings`, evaluates every reading, flags outliers and
// cross-validates. summary.seconds is left to the caller, which times its whole call.
FitResult fit_gathered(const std::vector<ReadingPair>& readings, const FitData& data,
                       const FitOptions& options);

}  // namespace rig::solver::internal
