// The attitude-independent scalar model on simulated data (only |F| given).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <string>
#include <vector>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::parameter;
using testing::Simulation;

Simulation scalar_simulation() {
  Simulation sim;
  sim.vector_reference = false;
  return sim;
}

FitOptions scalar_options() {
  FitOptions options;
  options.model = Model::kScalar;
  return options;
}

TEST(ScalarFit, RecoversMtMAndOffsetOnSimulatedData) {
  const Simulation sim = scalar_simulation();
  const FitResult result = fit(testing::simulate(sim, 300, 100, 31), scalar_options());
  // |M (Fm - b)| = |F| holds for M = R A^-1, any rotation R: M^T M = A^-T A^-1 is determined.
  const Mat3 A_inverse = sim.truth.A.inverse();
  const Mat3 expected_MtM = A_inverse.transpose() * A_inverse;
  // Noise 10 nT on 48 700 nT is 2e-4 per reading; over 300 readings the entries of M^T M are
  // known to a few 1e-5: 3e-4 is a loose but telling bound (the carrier's terms are ~1e-2).
  EXPECT_TRUE((result.M.transpose() * result.M).isApprox(expected_MtM, 3e-4))
      << result.M.transpose() * result.M << "\nexpected\n"
      << expected_MtM;
  // The upper-triangular M is the Cholesky factor of M^T M.
  const Mat3 expected_M = Eigen::LLT<Mat3>(expected_MtM).matrixU();
  for (const char* name : {"M11", "M12", "M13", "M22", "M23", "M33"}) {
    const int j = name[1] - '1';
    const int k = name[2] - '1';
    EXPECT_NEAR(parameter(result, name).value, expected_M(j, k),
                4 * parameter(result, name).std_error)
        << name;
  }
  for (int j = 0; j < 3; ++j) {
    const Parameter& p = parameter(result, "b" + std::to_string(j + 1));
    EXPECT_NEAR(p.value, sim.truth.b(j), 4 * p.std_error) << p.name;
  }
  // Held out: the total-field error is at the noise floor (as for affine).
  ASSERT_TRUE(result.test_set.has_value());
  EXPECT_LT(result.test_set->after.rms, 1.25 * sim.noise_nT);
  ASSERT_TRUE(result.sphere_coverage.has_value());
  EXPECT_DOUBLE_EQ(*result.sphere_coverage, 1.0);
  EXPECT_FALSE(result.decomposition.has_value());
  EXPECT_FALSE(result.readings.front().vector_residual_nT.has_value());
}

TEST(ScalarFit, FitsNineNoiseFreeReadingsExactly) {
  Simulation sim = scalar_simulation();
  sim.noise_nT = 0;
  const FitResult result = fit(testing::simulate(sim, 9, 0, 32), scalar_options());
  EXPECT_LT(result.fit_set.after.max_abs, 0.01);
  EXPECT_NEAR(result.b.x(), sim.truth.b.x(), 0.5);
}

TEST(ScalarFit, UsesTheTotalsOfVectorReadings) {
  const FitResult result = fit(testing::simulate(Simulation{}, 100, 0, 33), scalar_options());
  EXPECT_LT(result.fit_set.after.rms, 1.2 * Simulation{}.noise_nT);
  EXPECT_EQ(result.cross_validation_method, "leave-one-out");
  EXPECT_LT(result.cross_validation->after.rms, 1.3 * Simulation{}.noise_nT);
}

TEST(ScalarFit, HuberFlagsACorruptedReading) {
  std::vector<ReadingPair> readings = testing::simulate(scalar_simulation(), 60, 0, 36);
  readings[17].measured_nT.x() += 2000;
  FitOptions options = scalar_options();
  options.loss = Loss::kHuber;
  options.loss_scale_nT = 30;
  const FitResult result = fit(readings, options);
  EXPECT_EQ(result.outliers, std::vector<std::string>{"f17"});
  EXPECT_TRUE(result.readings[17].outlier);
  EXPECT_LT(std::abs(result.b.x() - scalar_simulation().truth.b.x()), 10.0);
}

TEST(ScalarFit, HuberAtTheDefaultScaleFlagsACorruptedReadingAndIgnoresIt) {
  // As above, without a scale: it is estimated from the data (1.345 sigma, ~13 nT), re-estimated
  // after each refinement pass. The good readings end as close to the noise as without the
  // corrupted one (within 5 %).
  std::vector<ReadingPair> readings = testing::simulate(scalar_simulation(), 60, 0, 36);
  std::vector<ReadingPair> clean = readings;
  clean.erase(clean.begin() + 17);
  readings[17].measured_nT.x() += 2000;
  FitOptions options = scalar_options();
  options.loss = Loss::kHuber;
  const FitResult result = fit(readings, options);
  EXPECT_EQ(result.outliers, std::vector<std::string>{"f17"});
  EXPECT_TRUE(result.loss_scale_auto);
  EXPECT_NEAR(result.loss_scale_nT, 1.345 * scalar_simulation().noise_nT,
              0.3 * 1.345 * scalar_simulation().noise_nT);
  double sum = 0;
  for (std::size_t i = 0; i < result.readings.size(); ++i) {
    if (i != 17) sum += result.readings[i].after_nT * result.readings[i].after_nT;
  }
  const double good_rms = std::sqrt(sum / static_cast<double>(result.readings.size() - 1));
  EXPECT_LT(good_rms, 1.05 * fit(clean, scalar_options()).fit_set.after.rms);
  EXPECT_TRUE(result.summary.converged) << result.summary.end_state;
}

TEST(ScalarFit, WarnsWhenTheDirectionsCoverLittleOfTheSphere) {
  // Three bands (tilts -20, 0, +20 degrees, all headings): enough to fit, but only a band of
  // the sphere is seen.
  const Simulation sim = scalar_simulation();
  std::mt19937 rng(37);
  std::vector<ReadingPair> readings;
  for (int i = 0; i < 36; ++i) {
    readings.push_back(testing::simulate_reading(sim, "b" + std::to_string(i), ReadingSet::kFit,
                                                 {10.0 * i, 20.0 * (i % 3 - 1), 0}, rng));
  }
  const FitResult result = fit(readings, scalar_options());
  ASSERT_TRUE(result.sphere_coverage.has_value());
  EXPECT_LT(*result.sphere_coverage, 0.5);
  bool warned = false;
  for (const std::string& w : result.warnings) {
    warned = warned || w.find("equal-area cells of the sphere") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

TEST(ScalarFit, RefusesReadingsInOnePlane) {
  // Rotations about the vertical axis only: the measured vectors trace one ellipse.
  const Simulation sim = scalar_simulation();
  std::mt19937 rng(34);
  std::vector<ReadingPair> readings;
  for (int i = 0; i < 36; ++i) {
    readings.push_back(testing::simulate_reading(sim, "p" + std::to_string(i), ReadingSet::kFit,
                                                 {10.0 * i, 0, 0}, rng));
  }
  try {
    fit(readings, scalar_options());
    FAIL() << "expected DataError";
  } catch (const DataError& error) {
    EXPECT_NE(std::string(error.what()).find("lie in one plane"), std::string::npos)
        << error.what();
  }
}

TEST(ScalarFit, RefusesFewerThanNineReadings) {
  try {
    fit(testing::simulate(scalar_simulation(), 8, 0, 35), scalar_options());
    FAIL() << "expected DataError";
  } catch (const DataError& error) {
    EXPECT_NE(std::string(error.what()).find("at least 9"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rig::solver
