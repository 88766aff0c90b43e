// A FitResult and FitOptions with every field set to a distinct, awkward value.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rig/solver/fit.h"

namespace rig::db::testing {

inline solver::Mat3 matrix(double base) {
  solver::Mat3 m;
  m << base + 0.1, base + 0.2, base + 0.3, base + 0.4, base + 0.5, base + 0.6, base + 0.7,
      base + 0.8, 1.0 / 3.0;
  return m;
}

inline solver::ErrorStats stats(double base) {
  return {.n = 7,
          .min = -base,
          .max = base * 2,
          .mean = base / 3,
          .rms = std::sqrt(base),
          .max_abs = base * 2};
}

inline solver::FitOptions full_options() {
  solver::FitOptions o;
  o.model = solver::Model::kScalar;
  o.loss = solver::Loss::kHuber;
  o.loss_scale_nT = 37.5;
  o.outlier_threshold = 3.25;
  o.orthogonality = matrix(0.01);
  o.cross_validate = false;
  o.leave_one_out_max = 123;
  o.k_folds = 7;
  o.condition_warning = 2.5e4;
  o.max_iterations = 77;
  return o;
}

inline solver::FitResult full_result() {
  solver::FitResult r;
  r.model = solver::Model::kAffine;
  r.loss = solver::Loss::kCauchy;
  r.loss_scale_nT = 12.5;
  r.A = matrix(1.0);
  r.M = matrix(-2.0);
  r.b = solver::Vec3(1234.5678901234567, -0.1, 1e-300);
  r.decomposition = solver::Decomposition{matrix(3.0), matrix(4.0), solver::Vec3(5, 6, 7), true};
  r.parameters = {{"A11", 1.1, 0.01}, {"b1", 1234.5, 2.5}};
  r.condition_number = std::numeric_limits<double>::infinity();  // stored as "Infinity"
  r.sphere_coverage = 0.625;
  r.readings = {{"t1", solver::ReadingSet::kFit, -258.125, 3.0000000000000004, 2.5,
                 solver::Vec3(0.5, -0.25, 0.125), false},
                {"t2", solver::ReadingSet::kTest, 3430.0, -91.0, std::nullopt, std::nullopt, true}};
  r.fit_set = {stats(100), stats(10)};
  r.test_set = solver::SetSummary{stats(200), stats(20)};
  r.cross_validation = solver::SetSummary{stats(300), stats(30)};
  r.cross_validation_method = "leave-one-out";
  r.outliers = {"t2"};
  r.warnings = {"condition number 1e+04 exceeds 1e+03", "second \"quoted\" warning"};
  r.summary = {"QR + NLopt LD_LBFGS", "FTOL_REACHED", 42, 1.5e6, 2.25, 0.0123};
  return r;
}

inline void expect_stats_eq(const solver::ErrorStats& a, const solver::ErrorStats& b) {
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.max, b.max);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(a.max_abs, b.max_abs);
}

inline void expect_set_eq(const solver::SetSummary& a, const solver::SetSummary& b) {
  expect_stats_eq(a.before, b.before);
  expect_stats_eq(a.after, b.after);
}

inline void expect_optional_set_eq(const std::optional<solver::SetSummary>& a,
                                   const std::optional<solver::SetSummary>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) expect_set_eq(*a, *b);
}

// Field by field, doubles exactly: the stored form must print as the fit did.
inline void expect_result_eq(const solver::FitResult& a, const solver::FitResult& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.loss, b.loss);
  EXPECT_EQ(a.loss_scale_nT, b.loss_scale_nT);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.M, b.M);
  EXPECT_EQ(a.b, b.b);
  ASSERT_EQ(a.decomposition.has_value(), b.decomposition.has_value());
  if (a.decomposition) {
    EXPECT_EQ(a.decomposition->C, b.decomposition->C);
    EXPECT_EQ(a.decomposition->K, b.decomposition->K);
    EXPECT_EQ(a.decomposition->Fc, b.decomposition->Fc);
    EXPECT_EQ(a.decomposition->orthogonality_given, b.decomposition->orthogonality_given);
  }
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].name, b.parameters[i].name);
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value);
    EXPECT_EQ(a.parameters[i].std_error, b.parameters[i].std_error);
  }
  EXPECT_EQ(a.condition_number, b.condition_number);
  EXPECT_EQ(a.sphere_coverage, b.sphere_coverage);
  ASSERT_EQ(a.readings.size(), b.readings.size());
  for (size_t i = 0; i < a.readings.size(); ++i) {
    const auto& x = a.readings[i];
    const auto& y = b.readings[i];
    EXPECT_EQ(x.label, y.label);
    EXPECT_EQ(x.set, y.set);
    EXPECT_EQ(x.before_nT, y.before_nT);
    EXPECT_EQ(x.after_nT, y.after_nT);
    EXPECT_EQ(x.cv_after_nT, y.cv_after_nT);
    EXPECT_EQ(x.vector_residual_nT, y.vector_residual_nT);
    EXPECT_EQ(x.outlier, y.outlier);
  }
  expect_set_eq(a.fit_set, b.fit_set);
  expect_optional_set_eq(a.test_set, b.test_set);
  expect_optional_set_eq(a.cross_validation, b.cross_validation);
  EXPECT_EQ(a.cross_validation_method, b.cross_validation_method);
  EXPECT_EQ(a.outliers, b.outliers);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.summary.algorithm, b.summary.algorithm);
  EXPECT_EQ(a.summary.termination, b.summary.termination);
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
  EXPECT_EQ(a.summary.initial_cost, b.summary.initial_cost);
  EXPECT_EQ(a.summary.final_cost, b.summary.final_cost);
  EXPECT_EQ(a.summary.seconds, b.summary.seconds);
}

inline void expect_options_eq(const solver::FitOptions& a, const solver::FitOptions& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.loss, b.loss);
  EXPECT_EQ(a.loss_scale_nT, b.loss_scale_nT);
  EXPECT_EQ(a.outlier_threshold, b.outlier_threshold);
  EXPECT_EQ(a.orthogonality, b.orthogonality);
  EXPECT_EQ(a.cross_validate, b.cross_validate);
  EXPECT_EQ(a.leave_one_out_max, b.leave_one_out_max);
  EXPECT_EQ(a.k_folds, b.k_folds);
  EXPECT_EQ(a.condition_warning, b.condition_warning);
  EXPECT_EQ(a.max_iterations, b.max_iterations);
}

}  // namespace rig::db::testing
