// Evaluation of a correction F^ = M (Fm - b) on readings, and cross-validation.
#pragma once

#include <vector>

#include "estimate.h"
#include "fit_data.h"
#include "rig/solver/fit.h"

namespace rig::solver::internal {

// Fills result->readings (every reading, fit and test: before |Fm| - |F|, after |F^| - |F|,
// and F^ - F where F is a vector) and the per-set summaries.
void evaluate_readings(const ReadingColumns& readings, const Mat3& M, const Vec3& b,
                       FitResult* result);

// Refits without each reading (leave-one-out, up to options.leave_one_out_max fit readings)
// or each of options.k_folds interleaved folds (reading i in fold i mod k), and evaluates the
// left-out readings: ReadingResult::cv_after_nT and result->cross_validation. When a refit
// cannot be made (too few attitudes, degenerate), leaves both empty and adds a warning.
// Affine (or attitude) with the l2 loss in k folds takes a shortcut with the same numbers
// (to roundoff): the R factor of each fold once, and each refit from the others' R factors.
void cross_validate(const ReadingColumns& readings, const FitData& data, const Estimate& full,
                    const FitOptions& options, FitResult* result);
// The same by a genuine refit of each fold's complement, whatever the model and loss: what
// the shortcut is tested against.
void cross_validate_by_refits(const ReadingColumns& readings, const FitData& data,
                              const Estimate& full, const FitOptions& options, FitResult* result);

}  // namespace rig::solver::internal
