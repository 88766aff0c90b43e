// The fit set as contiguous columns for the O(n) loops of the models: views of the
// readings' columns when every reading is in the fit set (no copy: at 10^6 readings a copy was 64
// MB of fresh pages), else a copy of the fit set's.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "estimate.h"
#include "rig/solver/fit.h"
#include "rig/solver/reading_columns.h"

namespace rig::solver::internal {

// The models fitted on the affine path (reference vectors, 12 unknowns): affine, and attitude,
// whose references are made from the lab field (fit_attitude()). Every model test in the
// solver's internals goes through this, so that attitude behaves as affine everywhere.
inline bool on_affine_path(Model model) {
  return model == Model::kAffine || model == Model::kAttitude;
}

struct FitData {
  FitData() = default;
  // Moving keeps the views valid (Eigen moves the owned buffers); a copy would not.
  FitData(FitData&&) = default;
  FitData& operator=(FitData&&) = default;
  FitData(const FitData&) = delete;
  FitData& operator=(const FitData&) = delete;

  const ReadingColumns* readings = nullptr;  // the caller's, for the labels and attitudes
  std::vector<std::size_t> index;            // position of each column in *readings
  // F (affine path only; no columns for scalar), Fm and |F|, nT.
  Eigen::Map<const Eigen::Matrix3Xd> reference{nullptr, 3, 0};
  Eigen::Map<const Eigen::Matrix3Xd> measured{nullptr, 3, 0};
  Eigen::Map<const Eigen::VectorXd> total{nullptr, 0};

  Eigen::Index size() const { return measured.cols(); }
  // The views above onto the owned copies below.
  void view_own();

  Eigen::Matrix3Xd own_reference;
  Eigen::Matrix3Xd own_measured;
  Eigen::VectorXd own_total;
};

// The readings of set `fit`. Throws DataError for non-finite values, an empty fit set, and
// (affine path) fit readings without a reference vector.
FitData gather_fit_data(const ReadingColumns& readings, Model model);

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
FitResult fit_gathered(const ReadingColumns& readings, const FitData& data,
                       const FitOptions& options);

}  // namespace rig::solver::internal
