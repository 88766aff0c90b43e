// Cross-validation's shortcut for affine l2 in k folds (a fold's R factor once, each refit
// from the others') against genuine refits of each fold's complement.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "evaluate.h"
#include "fit_data.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

// n readings of a sensor with A = I + 2 % cross terms and b of hundreds of nT, 10 nT noise,
// each at its own attitude on the sphere; `shape` bends the cover for the refusal cases.
enum class Shape { kSphere, kFewAttitudesButFoldZero, kPlanarButFoldZero };

std::vector<ReadingPair> simulated(int n, Shape shape, unsigned seed = 11) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 10);
  std::uniform_real_distribution<double> unit(-1, 1);
  Mat3 A;
  A << 1.02, 0.015, -0.01, -0.012, 0.985, 0.02, 0.008, -0.018, 1.01;
  const Vec3 b(420, -310, 150);
  std::vector<ReadingPair> out;
  for (int i = 0; i < n; ++i) {
    Vec3 direction(unit(rng), unit(rng), unit(rng));
    const bool fold_zero = i % 10 == 0;
    if (shape == Shape::kPlanarButFoldZero && !fold_zero) direction.z() = 0;
    const Vec3 F = direction.normalized() * 48000;
    const Vec3 Fm = A * F + b + Vec3(noise(rng), noise(rng), noise(rng));
    Attitude attitude{static_cast<double>(i % 360), static_cast<double>(i / 360), 0};
    if (shape == Shape::kFewAttitudesButFoldZero && !fold_zero)
      attitude = {static_cast<double>(i % 3), 0, 0};
    out.push_back(make_vector_pair("r" + std::to_string(i), ReadingSet::kFit, attitude, F, Fm));
  }
  return out;
}

FitResult by_refits(const std::vector<ReadingPair>& readings, FitOptions options) {
  options.cross_validate = false;
  FitResult result = fit(readings, options);
  options.cross_validate = true;
  const ReadingColumns columns(readings);
  const internal::FitData data = internal::gather_fit_data(columns, options.model);
  const internal::Estimate full =
      internal::estimate_model(options.model, data, internal::EstimateRequest{});
  internal::cross_validate_by_refits(columns, data, full, options, &result);
  return result;
}

TEST(CrossValidation, TheAffineFoldShortcutGivesTheRefitsNumbers) {
  const auto readings = simulated(5003, Shape::kSphere);  // k-fold: over leave_one_out_max
  const FitOptions options;
  const FitResult fast = fit(readings, options);
  const FitResult slow = by_refits(readings, options);
  EXPECT_EQ(fast.cross_validation_method, "10-fold");
  EXPECT_EQ(slow.cross_validation_method, "10-fold");
  ASSERT_EQ(fast.readings.size(), slow.readings.size());
  double worst = 0;
  for (std::size_t i = 0; i < fast.readings.size(); ++i) {
    ASSERT_TRUE(fast.readings[i].cv_after_nT && slow.readings[i].cv_after_nT) << i;
    worst =
        std::max(worst, std::abs(*fast.readings[i].cv_after_nT - *slow.readings[i].cv_after_nT));
  }
  EXPECT_LT(worst, 1e-6);  // nT, of errors of about 10 nT: roundoff, not another estimate
  ASSERT_TRUE(fast.cross_validation && slow.cross_validation);
  EXPECT_NEAR(fast.cross_validation->after.rms, slow.cross_validation->after.rms, 1e-9);
  // And the cross-validated errors are those of refits, not of the full fit.
  double moved = 0;
  for (const auto& r : fast.readings)
    moved = std::max(moved, std::abs(*r.cv_after_nT - r.after_nT));
  EXPECT_GT(moved, 1e-3);
}

// A fold whose complement the model refuses (too few attitudes, or coplanar references) is
// reported as the refits report it: cross-validation skipped, with the refit's reason.
TEST(CrossValidation, AFoldTheRefitRefusesIsReportedAsTheRefitsReportIt) {
  for (const Shape shape : {Shape::kFewAttitudesButFoldZero, Shape::kPlanarButFoldZero}) {
    const auto readings = simulated(2010, shape);
    const FitResult fast = fit(readings, {});
    const FitResult slow = by_refits(readings, {});
    EXPECT_FALSE(fast.cross_validation);
    EXPECT_EQ(fast.warnings, slow.warnings);
    ASSERT_FALSE(fast.warnings.empty());
    EXPECT_NE(fast.warnings.back().find("cross-validation (10-fold) skipped: without fold 1"),
              std::string::npos)
        << fast.warnings.back();
  }
}

}  // namespace
}  // namespace rig::solver
