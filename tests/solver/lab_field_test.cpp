// estimate_lab_field(): B = mean_i R_i Fr_i, its standard error and the residuals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "attitude_simulation.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using testing::axis_rotation;
using testing::kLabField_nT;

// An ideal sensor at each rotation reads R^T B_i.
std::vector<OrientedReading> ideal(const std::vector<Mat3>& rotations,
                                   const std::vector<Vec3>& table_fields) {
  std::vector<OrientedReading> out;
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    out.push_back({"r" + std::to_string(i), ReadingSet::kFit,
                   Attitude{static_cast<double>(i), 0, 0}, rotations[i],
                   rotations[i].transpose() * table_fields[i]});
  }
  return out;
}

std::vector<Mat3> random_rotations(int n, unsigned seed) {
  std::vector<Mat3> out;
  for (const Attitude& a : testing::random_attitudes(n, seed)) out.push_back(testing::rotation(a));
  return out;
}

TEST(LabFieldEstimate, ExactReadingsGiveTheFieldWithZeroResiduals) {
  const auto rotations = random_rotations(10, 201);
  const auto estimate =
      estimate_lab_field(ideal(rotations, std::vector<Vec3>(10, kLabField_nT)), "session 4");
  EXPECT_LT((estimate.lab_field.field_nT - kLabField_nT).norm(), 1e-9);
  EXPECT_LT(estimate.lab_field.std_error_nT.norm(), 1e-9);
  EXPECT_EQ(estimate.lab_field.source, "session 4");
  EXPECT_EQ(estimate.n, 10);
  ASSERT_EQ(estimate.residual_nT.size(), 10u);
  for (const double r : estimate.residual_nT) EXPECT_LT(r, 1e-9);
  EXPECT_LT(estimate.rms_residual_nT, 1e-9);
  EXPECT_LT(estimate.max_residual_nT, 1e-9);
  EXPECT_LT(estimate.rms_angle_deg, 1e-9);
}

TEST(LabFieldEstimate, AResidualIsThePerturbationOfItsReading) {
  // Readings 0 and 1 see B + d and B - d (d normal to B, 0.5 degrees): the mean stays B, their
  // residuals are |d| and their angles to B 0.5 degrees; the others' are zero.
  const int n = 8;
  const Vec3 normal = kLabField_nT.cross(Vec3::UnitX()).normalized();
  const Vec3 d = normal * kLabField_nT.norm() * std::tan(testing::radians(0.5));
  std::vector<Vec3> fields(n, kLabField_nT);
  fields[0] += d;
  fields[1] -= d;
  const auto estimate = estimate_lab_field(ideal(random_rotations(n, 202), fields), "");
  EXPECT_LT((estimate.lab_field.field_nT - kLabField_nT).norm(), 1e-9);
  EXPECT_NEAR(estimate.residual_nT[0], d.norm(), 1e-9);
  EXPECT_NEAR(estimate.residual_nT[1], d.norm(), 1e-9);
  for (int i = 2; i < n; ++i) EXPECT_LT(estimate.residual_nT[static_cast<std::size_t>(i)], 1e-9);
  EXPECT_NEAR(estimate.max_residual_nT, d.norm(), 1e-9);
  EXPECT_NEAR(estimate.rms_residual_nT, d.norm() * std::sqrt(2.0 / n), 1e-9);
  EXPECT_NEAR(estimate.rms_angle_deg, 0.5 * std::sqrt(2.0 / n), 1e-9);
}

TEST(LabFieldEstimate, StandardErrorIsTheSampleDeviationOverRootN) {
  // Table-frame estimates (100, 0, 10), (103, -6, 10), (97, 6, 13): mean (100, 0, 11);
  // deviations x 0, 3, -3; y 0, -6, 6; z -1, -1, 2; sample variances (n - 1 = 2) 9, 36, 3;
  // standard errors sqrt(9 / 3), sqrt(36 / 3), sqrt(3 / 3) = sqrt(3), 2 sqrt(3), 1.
  const std::vector<Vec3> fields{{100, 0, 10}, {103, -6, 10}, {97, 6, 13}};
  const std::vector<Mat3> rotations{Mat3::Identity(), axis_rotation(90, Vec3::UnitZ()),
                                    axis_rotation(180, Vec3(1, 1, 0))};
  const auto estimate = estimate_lab_field(ideal(rotations, fields), "");
  EXPECT_LT((estimate.lab_field.field_nT - Vec3(100, 0, 11)).norm(), 1e-12);
  EXPECT_NEAR(estimate.lab_field.std_error_nT(0), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(estimate.lab_field.std_error_nT(1), 2 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(estimate.lab_field.std_error_nT(2), 1.0, 1e-12);
  EXPECT_NEAR(estimate.residual_nT[1], std::sqrt(9.0 + 36.0 + 1.0), 1e-12);
}

TEST(LabFieldEstimate, RefusesFewerThanTwoReadings) {
  const auto one = ideal({Mat3::Identity()}, {kLabField_nT});
  EXPECT_THROW(estimate_lab_field(one, ""), DataError);
  EXPECT_THROW(estimate_lab_field({}, ""), DataError);
  auto bad = ideal({Mat3::Identity(), Mat3::Identity()}, {kLabField_nT, kLabField_nT});
  bad[1].measured_nT(2) = std::nan("");
  EXPECT_THROW(estimate_lab_field(bad, ""), DataError);
}

}  // namespace
}  // namespace rig::solver
