// Evaluation of a correction F^ = M (Fm - b) on readings, and cross-validation.
#pragma once

#include <vector>

#include "estimate.h"
#include "fit_data.h"
#include "rig/solver/fit.h"

namespace rig::solver::internal {

// Fills result->readings (every reading, fit and test: before |Fm| - |F|, after |F^| - |F|,
// and F^ - F where F is a vector) and the per-set summaries.
void evaluate_readings(const std::vector<ReadingPair>& readings, const Mat3& M, const Vec3& b,
                       FitResult* result);

// Refits without each reading (leave-one-out, up to options.leave_one_out_max fit readings)
// or each of options.k_folds interleaved folds (reading i in fold i mod k), and evaluates the
// left-out readings: ReadingResult::cv_after_nT and result->cross_validation. When a refit
// cannot be made (too few attitudes, degenerate), leaves both empty and adds a warning.
void cross_validate(const std::vector<ReadingPair>& readings, const FitData& data,
                    const Estimate& full, const FitOptions& options, FitResult* result);

}  // namespace rig::solver::internal
