// compose_corrections(): the sensor's own calibration after the carrier compensation.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "attitude_simulation.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using testing::Carrier;
using testing::kLabField_nT;
using testing::Sensor;

FitResult hand_made(Model model, const Mat3& M, const Vec3& b) {
  FitResult r;
  r.model = model;
  r.M = M;
  r.A = model == Model::kScalar ? Mat3::Identity() : Mat3(M.inverse());
  r.b = b;
  return r;
}

Mat3 random_near_identity(std::mt19937& rng) {
  std::uniform_real_distribution<double> small(-0.1, 0.1);
  Mat3 m = Mat3::Identity();
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += small(rng);
  return m;
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

TEST(Composition, IsTheSensorCalibrationAppliedAfterTheCarrierCompensation) {
  std::mt19937 rng(301);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 M_s = random_near_identity(rng);
    const Mat3 M_c = random_near_identity(rng);
    const Vec3 b_s = random_vector(rng, 500);
    const Vec3 b_c = random_vector(rng, 1000);
    const Vec3 Fm = random_vector(rng, 60000);
    const Composition c = compose_corrections(hand_made(Model::kAttitude, M_s, b_s),
                                              hand_made(Model::kAffine, M_c, b_c), {}, 1.0, "");
    const Vec3 two_steps = M_s * (M_c * (Fm - b_c) - b_s);
    EXPECT_LT((correct(c.M, c.b, Fm) - two_steps).norm(), 1e-9 * two_steps.norm());
    EXPECT_EQ(c.sensor_M, M_s);
    EXPECT_EQ(c.sensor_b, b_s);
  }
}

// One session: the reference phase (no carrier) and the carrier phase at the same attitudes.
struct Session {
  std::vector<OrientedReading> reference;
  std::vector<OrientedReading> carrier;
  std::vector<ReadingPair> pairs;  // (Fr, Fm)
  std::vector<Vec3> truth;         // F = Q R^T B, what the sensor's axes should read
};

Session simulate_session(const Sensor& sensor, const Carrier& carrier, int n_fit, int n_test,
                         double noise_nT, unsigned seed) {
  const auto attitudes = testing::random_attitudes(n_fit + n_test, seed);
  std::mt19937 rng(seed + 1);
  Session s;
  for (int i = 0; i < n_fit + n_test; ++i) {
    const Attitude& a = attitudes[static_cast<std::size_t>(i)];
    const Mat3 R = testing::rotation(a);
    const Vec3 F = R.transpose() * kLabField_nT;
    const Vec3 Fr = testing::reference_reading(sensor, F) + testing::gaussian(rng, noise_nT);
    const Vec3 Fm = testing::carrier_reading(sensor, carrier, F) + testing::gaussian(rng, noise_nT);
    const std::string label = testing::label_of(i, n_fit);
    const ReadingSet set = testing::set_of(i, n_fit);
    s.reference.push_back({label, set, a, R, Fr});
    s.carrier.push_back({label, set, a, R, Fm});
    s.pairs.push_back(make_vector_pair(label, set, a, Fr, Fm));
    s.truth.push_back(F);
  }
  return s;
}

struct Fits {
  FitResult sensor;   // fit_attitude on the reference phase
  FitResult carrier;  // affine fit of Fm on Fr
  FitResult single;   // fit_attitude on the carrier phase: the whole chain in one fit
  Composition composed;
};

Fits fit_session(const Session& s) {
  Fits f;
  f.sensor = fit_attitude(s.reference, testing::attitude_options(), "+z,+y,+x");
  f.carrier = fit(s.pairs, FitOptions{});
  f.single = fit_attitude(s.carrier, testing::attitude_options(), "+z,+y,+x");
  f.composed = compose_corrections(f.sensor, f.carrier, s.pairs, kLabField_nT.norm(), "reference");
  return f;
}

Sensor realistic_sensor() {
  Sensor sensor;
  sensor.C = testing::non_orthogonality(0.2, -0.1, 0.15);
  sensor.mounting = testing::axis_rotation(1.0, Vec3(0, 1, 1));
  return sensor;
}

TEST(Composition, OfAnExactSessionIsTheSingleAttitudeFitAndRestoresTheField) {
  const Session s =
      simulate_session(realistic_sensor(), testing::realistic_carrier(), 24, 6, 0, 302);
  const Fits f = fit_session(s);
  EXPECT_LT((f.composed.M - f.single.M).norm() / f.single.M.norm(), 1e-9);
  EXPECT_LT((f.composed.b - f.single.b).norm() / kLabField_nT.norm(), 1e-9);
  for (std::size_t i = 0; i < s.pairs.size(); ++i) {
    const Vec3 F = correct(f.composed.M, f.composed.b, s.pairs[i].measured_nT);
    EXPECT_LT((F - s.truth[i]).norm(), 1e-9 * kLabField_nT.norm()) << i;
  }
  EXPECT_EQ(f.composed.sensor_model, Model::kAttitude);
  EXPECT_EQ(f.composed.sensor_source, "reference");
  EXPECT_EQ(f.composed.sensor_M, f.sensor.M);
  EXPECT_EQ(f.composed.sensor_b, f.sensor.b);
}

TEST(Composition, OfANoisySessionRestoresTheFieldAndAgreesWithTheSingleFit) {
  const double noise_nT = 1.5;
  const Session s =
      simulate_session(realistic_sensor(), testing::realistic_carrier(), 24, 6, noise_nT, 303);
  const Fits f = fit_session(s);

  // F^ against F: each of the two fits adds about the noise; per axis within a few sigma.
  double sum_squares = 0;
  for (std::size_t i = 0; i < s.pairs.size(); ++i) {
    sum_squares +=
        (correct(f.composed.M, f.composed.b, s.pairs[i].measured_nT) - s.truth[i]).squaredNorm();
  }
  EXPECT_LT(std::sqrt(sum_squares / (3.0 * static_cast<double>(s.pairs.size()))), 2.5 * noise_nT);
  // What the product claims: the composition is the single fit of the carrier phase against
  // the lab field, to within the fits' errors (1e-4 of a gain ~ 5 nT on 48 700 nT).
  EXPECT_LT((f.composed.M - f.single.M).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((f.composed.b - f.single.b).cwiseAbs().maxCoeff(), 5.0);

  ASSERT_EQ(f.composed.stages.size(), 4u);
  const auto& stages = f.composed.stages;
  EXPECT_EQ(stages[0].name, "raw");
  EXPECT_EQ(stages[1].name, "sensor");
  EXPECT_EQ(stages[2].name, "carrier");
  EXPECT_EQ(stages[3].name, "composed");
  for (const auto& stage : stages) {
    EXPECT_EQ(stage.fit.n, 24) << stage.name;
    EXPECT_EQ(stage.test.n, 6) << stage.name;
  }
  EXPECT_GT(stages[0].fit.rms, 500.0);  // hard iron of ~1 000 nT
  EXPECT_LT(stages[1].fit.rms, 2.5 * noise_nT);
  EXPECT_GT(stages[2].fit.rms, 20.0);  // the sensor's scale factors and offsets remain
  EXPECT_LT(stages[3].fit.rms, stages[2].fit.rms);
  EXPECT_LT(stages[3].fit.rms, 2.5 * noise_nT);
  EXPECT_LT(stages[3].test.rms, 3.0 * noise_nT);
  // The composed stage is the correction applied to the measured readings, as the single fit's.
  EXPECT_NEAR(stages[3].fit.rms, f.single.fit_set.after.rms, 1.0);
}

TEST(Composition, AcceptsAScalarSensorCalibration) {
  const FitResult sensor = hand_made(Model::kScalar, Mat3::Identity() * 1.01, Vec3(1, 2, 3));
  const FitResult carrier = hand_made(Model::kAffine, Mat3::Identity(), Vec3::Zero());
  const Composition c = compose_corrections(sensor, carrier, {}, 1.0, "scalar");
  EXPECT_EQ(c.sensor_model, Model::kScalar);
  EXPECT_EQ(c.stages.size(), 4u);
  EXPECT_EQ(c.stages[0].fit.n, 0);
}

TEST(Composition, RefusesOtherModelsAndPairsWithoutAReferenceVector) {
  const FitResult sensor = hand_made(Model::kAttitude, Mat3::Identity(), Vec3::Zero());
  const FitResult carrier = hand_made(Model::kAffine, Mat3::Identity(), Vec3::Zero());
  const FitResult affine_sensor = hand_made(Model::kAffine, Mat3::Identity(), Vec3::Zero());
  const FitResult scalar_carrier = hand_made(Model::kScalar, Mat3::Identity(), Vec3::Zero());
  EXPECT_THROW(compose_corrections(affine_sensor, carrier, {}, 1.0, ""), std::invalid_argument);
  EXPECT_THROW(compose_corrections(sensor, scalar_carrier, {}, 1.0, ""), std::invalid_argument);
  const std::vector<ReadingPair> totals{
      make_scalar_pair("p1", ReadingSet::kFit, {}, 48000.0, Vec3(48000, 0, 0))};
  try {
    compose_corrections(sensor, carrier, totals, 48000.0, "");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'p1' has no reference vector"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rig::solver
