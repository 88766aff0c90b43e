// The fit set gathered into contiguous columns, once, for the O(n) loops of the models.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "estimate.h"
#include "rig/solver/fit.h"

namespace rig::solver::internal {

struct FitData {
  const std::vector<ReadingPair>* readings = nullptr;  // the caller's, for the attitudes
  std::vector<std::size_t> index;                      // position of each column in *readings
  Eigen::Matrix3Xd reference;                          // F, nT (affine only; empty for scalar)
  Eigen::Matrix3Xd measured;                           // Fm, nT
  Eigen::VectorXd total;                               // |F|, nT

  Eigen::Index size() const { return measured.cols(); }
};

// The readings of set `fit`. Throws DataError for non-finite values, an empty fit set, and
// (affine) fit readings without a reference vector.
FitData gather_fit_data(const std::vector<ReadingPair>& readings, Model model);

// The columns whose keep[i] is true.
FitData subset(const FitData& data, const std::vector<char>& keep);

// Distinct attitudes (equal (phi, gamma, theta) triples count once), counted up to `limit`.
int count_distinct_attitudes(const FitData& data, int limit);

// Checks what the model needs (affine: 4 distinct attitudes) and fits it.
Estimate estimate_model(Model model, const FitData& data, const EstimateRequest& request);

}  // namespace rig::solver::internal
