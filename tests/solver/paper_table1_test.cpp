// The paper's Table 1 (Xu et al. 2012): reference = the field without the iron block,
// measured = with it. The expected A and b come from an independent least-squares fit of
// Fm = A F + b to these 24 numbers (not from this code); the before errors are |Fm| - |F|.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

struct Row {
  const char* label;
  Attitude attitude;
  Vec3 reference;
  Vec3 measured;
};

std::vector<ReadingPair> table1() {
  const std::array<Row, 8> rows{{
      {"t1", {0, 0, 0}, {-17811, 24485, 35504}, {-16214, 25628, 36443}},
      {"t2", {45, 12, 16}, {-7045, 22012, 40520}, {-5469, 23690, 42141}},
      {"t3", {90, 4, -8}, {29391, 15450, 33113}, {29270, 17596, 36119}},
      {"t4", {135, 20, 8}, {25133, -16369, 35879}, {25189, -13637, 38534}},
      {"t5", {180, 16, -12}, {23255, -33138, 23351}, {22723, -30912, 25120}},
      {"t6", {225, -8, 4}, {-7251, -24485, 39032}, {-6156, -22245, 40098}},
      {"t7", {270, -4, 20}, {-35568, -15028, 26358}, {-33554, -13592, 25781}},
      {"t8", {315, 8, -20}, {-15612, -530, 43866}, {-13992, 1413, 45620}},
  }};
  std::vector<ReadingPair> readings;
  for (const Row& row : rows) {
    readings.push_back(
        make_vector_pair(row.label, ReadingSet::kFit, row.attitude, row.reference, row.measured));
  }
  return readings;
}

TEST(AffineFit, ReproducesPaperTable1) {
  const FitResult result = fit(table1(), FitOptions{});
  const Mat3 expected_A{
      {0.96347, 0.00604, 0.02567}, {0.01575, 0.98501, 0.03390}, {0.04522, 0.00756, 1.05855}};
  const Vec3 expected_b{17.89, 725.59, -445.55};
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(result.A(j, k), expected_A(j, k), 1e-4) << j << k;
    EXPECT_NEAR(result.b(j), expected_b(j), 0.05) << j;
  }
  EXPECT_TRUE((result.M * result.A).isIdentity(1e-12));
}

TEST(AffineFit, FlagsNoOutliersAndWarnsOfNothingOnPaperTable1) {
  const FitResult result = fit(table1(), FitOptions{});
  EXPECT_TRUE(result.outliers.empty());
  EXPECT_TRUE(result.warnings.empty());
  EXPECT_LT(result.condition_number, 100);
  ASSERT_EQ(result.parameters.size(), 12u);
  EXPECT_EQ(result.parameters.front().name, "A11");
  EXPECT_EQ(result.parameters.back().name, "b3");
}

TEST(AffineFit, EvaluatesTotalOnlyTestReadings) {
  // Table 2 style: a test reading with only a reference total is evaluated on totals.
  std::vector<ReadingPair> readings = table1();
  readings.push_back(
      make_scalar_pair("v", ReadingSet::kTest, {0, 32, -32}, 46659, Vec3(-16214, 25628, 36443)));
  const FitResult result = fit(readings, FitOptions{});
  ASSERT_TRUE(result.test_set.has_value());
  EXPECT_EQ(result.test_set->after.n, 1);
  const ReadingResult& v = result.readings.back();
  EXPECT_FALSE(v.vector_residual_nT.has_value());
  EXPECT_FALSE(v.cv_after_nT.has_value());
  EXPECT_NEAR(v.before_nT, Vec3(-16214, 25628, 36443).norm() - 46659, 1e-9);
}

TEST(AffineFit, ReportsPaperTable1BeforeErrors) {
  const FitResult result = fit(table1(), FitOptions{});
  const std::array<double, 8> expected{749, 2004, 2815, 1249, -878, -377, -2307, 1174};
  ASSERT_EQ(result.readings.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(result.readings[i].before_nT, expected[i], 1.0) << result.readings[i].label;
  }
  EXPECT_EQ(result.fit_set.before.n, 8);
  EXPECT_NEAR(result.fit_set.before.max, 2815, 1.0);
  EXPECT_NEAR(result.fit_set.before.min, -2307, 1.0);
}

TEST(AffineFit, LeavesOneOutOnPaperTable1) {
  const FitResult result = fit(table1(), FitOptions{});
  EXPECT_EQ(result.cross_validation_method, "leave-one-out");
  ASSERT_TRUE(result.cross_validation.has_value());
  EXPECT_EQ(result.cross_validation->after.n, 8);
  for (const ReadingResult& r : result.readings) {
    ASSERT_TRUE(r.cv_after_nT.has_value()) << r.label;
    // Left out, a reading is predicted worse than when it is part of the fit.
    EXPECT_GE(std::abs(*r.cv_after_nT), std::abs(r.after_nT) - 1e-6) << r.label;
  }
  // Print the figures the README quotes next to the paper's claim of +-91 nT.
  for (const ReadingResult& r : result.readings) {
    std::printf("%s before %9.2f after %9.3f loo %9.3f\n", r.label.c_str(), r.before_nT, r.after_nT,
                *r.cv_after_nT);
  }
  std::printf("after rms %.3f max|e| %.3f; loo rms %.3f max|e| %.3f; cond %.4g\n",
              result.fit_set.after.rms, result.fit_set.after.max_abs,
              result.cross_validation->after.rms, result.cross_validation->after.max_abs,
              result.condition_number);
}

}  // namespace
}  // namespace rig::solver
