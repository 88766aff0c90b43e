// The attitude model: the affine fit against the lab field turned into the sensor frame,
// what it recovers, what it refuses, and the models fit() leaves to their own entry points.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "attitude_simulation.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using testing::attitude_options;
using testing::axis_rotation;
using testing::kLabField_nT;
using testing::Sensor;

std::string attitude_data_error(const std::vector<OrientedReading>& readings,
                                const FitOptions& options) {
  try {
    fit_attitude(readings, options, "+z,+y,+x");
  } catch (const DataError& error) {
    return error.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_contains(const std::vector<std::string>& texts, const std::string& part) {
  for (const auto& t : texts) {
    if (contains(t, part)) return true;
  }
  return false;
}

// Exact readings Fr = A R^T B + b at the given rotations (attitudes only label them).
std::vector<OrientedReading> exact_readings(const Sensor& sensor,
                                            const std::vector<Mat3>& rotations,
                                            const Vec3& lab_nT) {
  std::vector<OrientedReading> out;
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Vec3 Fr = testing::reference_reading(sensor, rotations[i].transpose() * lab_nT);
    out.push_back({"r" + std::to_string(i), ReadingSet::kFit,
                   Attitude{static_cast<double>(i), 0, 0}, rotations[i], Fr});
  }
  return out;
}

TEST(AttitudeFit, RecoversTheSensorAndItsMountingWithinStandardErrors) {
  Sensor sensor;
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  sensor.mounting = axis_rotation(1.5, axis);
  const double noise_nT = 5.0;
  const auto readings = testing::sensor_readings(sensor, 24, 6, noise_nT, 101);
  const FitResult result = fit_attitude(readings, attitude_options(), "+z,+y,+x");

  EXPECT_EQ(result.model, Model::kAttitude);
  const Mat3 A = sensor.A();
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      const std::string name = "A" + std::to_string(j + 1) + std::to_string(k + 1);
      const Parameter& p = testing::parameter(result, name);
      EXPECT_NEAR(p.value, A(j, k), 4 * p.std_error) << name;
      EXPECT_GT(p.std_error, 0) << name;
    }
    const std::string name = "b" + std::to_string(j + 1);
    const Parameter& p = testing::parameter(result, name);
    EXPECT_NEAR(p.value, sensor.b()(j), 4 * p.std_error) << name;
  }
  // 72 equations, 12 unknowns: the total-field RMS is about the per-axis noise.
  EXPECT_GT(result.fit_set.after.rms, 0.5 * noise_nT);
  EXPECT_LT(result.fit_set.after.rms, 1.5 * noise_nT);
  ASSERT_TRUE(result.test_set);
  EXPECT_LT(result.test_set->after.rms, 2.0 * noise_nT);
  EXPECT_GT(result.fit_set.before.rms, 20.0);  // the scale factors and offsets uncorrected

  ASSERT_TRUE(result.attitude);
  // S diagonal and C = I: the rotation closest to A = S Q is Q itself.
  EXPECT_NEAR(result.attitude->frame.angle_deg, 1.5, 0.01);
  EXPECT_GT(result.attitude->frame.axis.dot(axis), std::cos(testing::radians(1.0)));
  EXPECT_EQ(result.attitude->chain, "+z,+y,+x");
  EXPECT_EQ(result.attitude->lab_field.source, "test lab");
  EXPECT_EQ(result.attitude->lab_field.field_nT, kLabField_nT);
  // The affine path's statistics come along.
  EXPECT_TRUE(result.decomposition);
  ASSERT_TRUE(result.cross_validation);
  EXPECT_EQ(result.cross_validation_method, "leave-one-out");
  EXPECT_EQ(result.readings.size(), 30u);
  EXPECT_GT(result.summary.seconds, 0);
  EXPECT_TRUE(result.outliers.empty());
}

TEST(AttitudeFit, RecoversExactDataExactly) {
  Sensor sensor;
  sensor.C = testing::non_orthogonality(0.3, -0.2, 0.15);
  sensor.mounting = axis_rotation(2.0, Vec3(1, 1, 0));
  const auto readings = testing::sensor_readings(sensor, 24, 0, 0.0, 102);
  const FitResult result = fit_attitude(readings, attitude_options(), "+z,+y,+x");

  const Mat3 A = sensor.A();
  EXPECT_LT((result.A - A).norm() / A.norm(), 1e-9);
  EXPECT_LT((result.M - A.inverse()).norm() / A.inverse().norm(), 1e-9);
  EXPECT_LT((result.b - sensor.b()).norm() / kLabField_nT.norm(), 1e-9);
  EXPECT_LT(result.fit_set.after.max_abs, 1e-4);

  // The frame is the polar factor of A: a rotation Q with A Q^T symmetric positive definite.
  ASSERT_TRUE(result.attitude);
  const Mat3& Q = result.attitude->frame.rotation;
  EXPECT_LT((Q * Q.transpose() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-12);
  const Mat3 P = result.A * Q.transpose();
  EXPECT_LT((P - P.transpose()).norm(), 1e-9);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(P).eigenvalues().minCoeff(), 0.9);
}

TEST(AttitudeFit, RunsTheAffinePathsRobustLossAndOutlierFlagging) {
  const Sensor sensor;
  auto readings = testing::sensor_readings(sensor, 24, 0, 2.0, 103);
  readings[5].measured_nT += Vec3(3000, -1500, 0);
  FitOptions options = attitude_options();
  const FitResult l2 = fit_attitude(readings, options, "+z,+y,+x");
  options.loss = Loss::kHuber;
  options.loss_scale_nT = 10;
  options.outlier_threshold = 5;  // at 4, a 6.4 nT reading (chi-square 10 for 3 dof) flags too
  const FitResult huber = fit_attitude(readings, options, "+z,+y,+x");
  EXPECT_EQ(huber.loss, Loss::kHuber);
  EXPECT_TRUE(huber.readings[5].outlier);
  EXPECT_EQ(huber.outliers, std::vector<std::string>{"f5"});
  // The 3 350 nT reading pulls the l2 fit by ~5e-3 of a gain; Huber hardly at all.
  EXPECT_GT((l2.A - sensor.A()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((huber.A - sensor.A()).cwiseAbs().maxCoeff(), 2e-4);
}

TEST(AttitudeFit, RefusesFewerThanFourAttitudes) {
  const auto three = testing::sensor_readings(Sensor{}, 3, 0, 1.0, 104);
  std::string message = attitude_data_error(three, attitude_options());
  EXPECT_TRUE(contains(message, "3 distinct fit attitudes")) << message;
  EXPECT_TRUE(contains(message, "at least 4")) << message;

  // Repeating an attitude adds readings, not attitudes; test readings do not count.
  auto repeated = three;
  repeated.push_back(three[0]);
  repeated.push_back(testing::sensor_readings(Sensor{}, 0, 1, 1.0, 105)[0]);
  message = attitude_data_error(repeated, attitude_options());
  EXPECT_TRUE(contains(message, "3 distinct fit attitudes")) << message;

  message = attitude_data_error({}, attitude_options());
  EXPECT_TRUE(contains(message, "0 distinct fit attitudes")) << message;
}

TEST(AttitudeFit, RefusesRotationsAboutTheLabFieldOnly) {
  // Turning the sensor about B leaves R^T B where it was: one reference, twelve times.
  std::vector<Mat3> rotations;
  for (int i = 0; i < 12; ++i) rotations.push_back(axis_rotation(30.0 * i, kLabField_nT));
  const std::string message =
      attitude_data_error(exact_readings(Sensor{}, rotations, kLabField_nT), attitude_options());
  EXPECT_TRUE(contains(message, "about the lab field")) << message;
  EXPECT_TRUE(contains(message, "the same at each")) << message;
}

TEST(AttitudeFit, RefusesRotationsAboutOneTableAxisAsOnePlane) {
  std::vector<Mat3> rotations;
  for (int i = 0; i < 24; ++i) rotations.push_back(axis_rotation(15.0 * i, Vec3::UnitZ()));
  // B horizontal: the sensor-frame fields are a circle in the xy plane.
  const Vec3 horizontal(20000, 8000, 0);
  std::string message = attitude_data_error(exact_readings(Sensor{}, rotations, horizontal),
                                            attitude_options(horizontal));
  EXPECT_TRUE(contains(message, "24 fit attitudes turn the lab field through one plane only"))
      << message;
  EXPECT_TRUE(contains(message, "tilt the sensor out of it")) << message;
  // B dipping: a cone about z, whose tips still lie in one plane.
  message =
      attitude_data_error(exact_readings(Sensor{}, rotations, kLabField_nT), attitude_options());
  EXPECT_TRUE(contains(message, "plane")) << message;
  // The plane's normal is the axis the table turned about (its sign is arbitrary).
  EXPECT_TRUE(contains(message, "0.000, 1.000) in the sensor frame") ||
              contains(message, "0.000, -1.000) in the sensor frame"))
      << message;
}

TEST(AttitudeFit, RefusesWhereTheAffinePathWouldAndAcceptsATiltOutOfThePlane) {
  std::vector<Mat3> rotations;
  for (int i = 0; i < 24; ++i) rotations.push_back(axis_rotation(15.0 * i, Vec3::UnitZ()));
  auto readings = exact_readings(Sensor{}, rotations, kLabField_nT);
  // The same references as pairs: the affine fit refuses them too (one threshold for both).
  std::vector<ReadingPair> pairs;
  for (const auto& r : readings) {
    pairs.push_back(make_vector_pair(r.label, r.set, r.attitude,
                                     r.rotation.transpose() * kLabField_nT, r.measured_nT));
  }
  EXPECT_THROW(fit(pairs, FitOptions{}), DataError);
  // Two attitudes tilted by 30 degrees take the references out of the plane.
  for (int i = 0; i < 2; ++i) {
    const Mat3 R = axis_rotation(30.0, Vec3::UnitX()) * axis_rotation(120.0 * i, Vec3::UnitZ());
    readings.push_back({"tilt" + std::to_string(i), ReadingSet::kFit, Attitude{0, 30, 120.0 * i}, R,
                        testing::reference_reading(Sensor{}, R.transpose() * kLabField_nT)});
  }
  const FitResult result = fit_attitude(readings, attitude_options(), "+z,+y,+x");
  EXPECT_LT((result.A - Sensor{}.A()).norm(), 1e-9);
}

TEST(AttitudeFit, NeedsModelAttitudeAndTheLabField) {
  const auto readings = testing::sensor_readings(Sensor{}, 12, 0, 1.0, 106);
  FitOptions no_field;
  no_field.model = Model::kAttitude;
  EXPECT_THROW(fit_attitude(readings, no_field, ""), std::invalid_argument);
  FitOptions affine = attitude_options();
  affine.model = Model::kAffine;
  EXPECT_THROW(fit_attitude(readings, affine, ""), std::invalid_argument);
}

TEST(AttitudeFit, WarnsWhenTheLabFieldsUncertaintyExceedsTheFitsError) {
  const auto readings = testing::sensor_readings(Sensor{}, 24, 0, 2.0, 107);
  const FitResult uncertain =
      fit_attitude(readings, attitude_options(kLabField_nT, Vec3(40, 40, 40)), "");
  EXPECT_TRUE(any_contains(uncertain.warnings, "lab field's uncertainty (69.3 nT"));
  EXPECT_TRUE(any_contains(uncertain.warnings, "limits the fit's accuracy"));
  const FitResult precise =
      fit_attitude(readings, attitude_options(kLabField_nT, Vec3(0.2, 0.2, 0.2)), "");
  EXPECT_FALSE(any_contains(precise.warnings, "lab field"));
  EXPECT_TRUE(precise.warnings.empty()) << precise.warnings.front();
}

TEST(Fit, LeavesAttitudeAndOrthogonalityToTheirOwnEntryPoints) {
  const auto pairs = testing::simulate(testing::Simulation{}, 12, 0, 108);
  FitOptions options = attitude_options();
  try {
    fit(pairs, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "use fit_attitude")) << e.what();
  }
  options.model = Model::kOrthogonality;
  try {
    fit(pairs, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "plane scans: use fit_orthogonality")) << e.what();
  }
}

TEST(FitOptions, AttitudeNeedsAFiniteLabField) {
  std::string error;
  FitOptions options;
  options.model = Model::kAttitude;
  EXPECT_FALSE(options.is_valid(&error));
  EXPECT_TRUE(contains(error, "lab field")) << error;

  options = attitude_options(Vec3(1, std::nan(""), 3));
  EXPECT_FALSE(options.is_valid(&error));
  EXPECT_TRUE(contains(error, "not finite")) << error;
  options = attitude_options(Vec3::Zero());
  EXPECT_FALSE(options.is_valid(&error));
  options = attitude_options(kLabField_nT, Vec3(1, -1, 1));
  EXPECT_FALSE(options.is_valid(&error));
  options = attitude_options(kLabField_nT, Vec3(1, INFINITY, 1));
  EXPECT_FALSE(options.is_valid(&error));

  // Any model may carry the lab field (a composed sensor fit uses it), but it must be finite.
  options = attitude_options();
  options.model = Model::kAffine;
  EXPECT_TRUE(options.is_valid(&error)) << error;
  options.lab_field->field_nT(0) = INFINITY;
  EXPECT_FALSE(options.is_valid(&error));
  EXPECT_TRUE(attitude_options().is_valid(&error)) << error;
}

}  // namespace
}  // namespace rig::solver
