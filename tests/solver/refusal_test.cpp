// What fit() refuses, and the warnings it gives instead of refusing.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::Simulation;

// Runs fit and returns the DataError's message ("" when nothing was thrown).
std::string data_error(const std::vector<ReadingPair>& readings, const FitOptions& options) {
  try {
    fit(readings, options);
  } catch (const DataError& error) {
    return error.what();
  }
  return "";
}

std::vector<ReadingPair> readings_at(const std::vector<Attitude>& attitudes, unsigned seed,
                                     const Simulation& sim = Simulation{}) {
  std::mt19937 rng(seed);
  std::vector<ReadingPair> readings;
  for (std::size_t i = 0; i < attitudes.size(); ++i) {
    readings.push_back(testing::simulate_reading(sim, "r" + std::to_string(i), ReadingSet::kFit,
                                                 attitudes[i], rng));
  }
  return readings;
}

TEST(AffineFit, RefusesFewerThanFourDistinctAttitudes) {
  // Three attitudes, each read twice: 18 equations, but only 9 independent ones.
  const std::vector<Attitude> attitudes{{0, 0, 0},   {0, 0, 0},      {90, 30, 0},
                                        {90, 30, 0}, {200, -40, 60}, {200, -40, 60}};
  const std::string message = data_error(readings_at(attitudes, 41), FitOptions{});
  EXPECT_NE(message.find("3 distinct attitudes"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 4"), std::string::npos) << message;
}

TEST(AffineFit, RefusesCoplanarReferences) {
  // Rotations about the vertical axis only: the references lie on a cone, i.e. in a plane
  // (not through the origin), and [F 1] is rank-deficient.
  std::vector<Attitude> attitudes;
  for (int i = 0; i < 24; ++i) attitudes.push_back({15.0 * i, 0, 0});
  const std::string message = data_error(readings_at(attitudes, 42), FitOptions{});
  EXPECT_NE(message.find("reference directions are nearly coplanar"), std::string::npos) << message;
  EXPECT_NE(message.find("singular value"), std::string::npos) << message;
}

TEST(AffineFit, RefusesTotalOnlyReferences) {
  Simulation sim;
  sim.vector_reference = false;
  const std::string message = data_error(testing::simulate(sim, 20, 0, 43), FitOptions{});
  EXPECT_NE(message.find("--model scalar"), std::string::npos) << message;
}

TEST(AffineFit, RefusesAnEmptyFitSet) {
  const std::string message = data_error(testing::simulate(Simulation{}, 0, 10, 44), FitOptions{});
  EXPECT_NE(message.find("no readings in the fit set"), std::string::npos) << message;
}

// Issue 10: one reading of 1e308 nT ended in FAILURE with an infinite cost, and was stored.
TEST(AffineFit, RefusesAFitWhoseCostIsNotFinite) {
  auto readings = testing::simulate(Simulation{}, 12, 0, 45);
  readings[3].measured_nT.x() = 1e308;
  const std::string message = data_error(readings, FitOptions{});
  EXPECT_NE(message.find("non-finite cost"), std::string::npos) << message;
}

TEST(ScalarFit, RefusesAReadingOfMinus1e308) {
  auto readings = testing::simulate(Simulation{}, 24, 0, 46);
  readings[5].measured_nT.y() = -1e308;
  FitOptions options;
  options.model = Model::kScalar;
  // Refused one way or another (here the outlier flattens the centred measurements), never
  // a fit.
  EXPECT_FALSE(data_error(readings, options).empty());
}

TEST(AffineFit, WarnsWhenPoorlyConditioned) {
  // All attitudes within a few degrees of level: the references fill a small cap, nearly
  // (but not exactly) a plane, and the constant column is nearly a combination of the rest.
  std::mt19937 rng(45);
  std::uniform_real_distribution<double> small(-3.0, 3.0);
  std::vector<Attitude> attitudes;
  for (int i = 0; i < 40; ++i) attitudes.push_back({small(rng), small(rng), small(rng)});
  Simulation sim;
  sim.noise_nT = 0.1;
  const FitResult result = fit(readings_at(attitudes, 46, sim), FitOptions{});
  EXPECT_GT(result.condition_number, 1e3);
  ASSERT_FALSE(result.warnings.empty());
  EXPECT_NE(result.warnings.front().find("poorly conditioned"), std::string::npos)
      << result.warnings.front();
}

TEST(CrossValidation, IsSkippedWhenALeftOutReadingLeavesTooFewAttitudes) {
  const std::vector<Attitude> attitudes{
      {0, 0, 0}, {90, 30, 0}, {200, -40, 60}, {300, 60, -90}, {300, 60, -90}};
  const FitResult result = fit(readings_at(attitudes, 47), FitOptions{});
  EXPECT_FALSE(result.cross_validation.has_value());
  EXPECT_TRUE(result.cross_validation_method.empty());
  bool warned = false;
  for (const std::string& w : result.warnings) {
    warned = warned || w.find("cross-validation (leave-one-out) skipped") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  for (const ReadingResult& r : result.readings) EXPECT_FALSE(r.cv_after_nT.has_value());
}

TEST(FitOptions, RejectsUnusableValues) {
  const auto invalid = [](auto change) {
    FitOptions options;
    change(options);
    std::string error;
    const bool valid = options.is_valid(&error);
    return !valid && !error.empty();
  };
  EXPECT_TRUE(invalid([](FitOptions& o) { o.loss_scale_nT = -5; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.loss_scale_nT = std::nan(""); }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.loss_scale_nT = HUGE_VAL; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.outlier_threshold = 0; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.k_folds = 1; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.leave_one_out_max = -1; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.max_iterations = 0; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.condition_warning = 0.5; }));
  EXPECT_TRUE(invalid([](FitOptions& o) { o.orthogonality = Mat3::Zero(); }));
  std::string error;
  EXPECT_TRUE(FitOptions{}.is_valid(&error)) << error;
}

TEST(FitOptions, TheLossScaleIsAutomaticByDefaultAndAFixedOneIsKept) {
  EXPECT_EQ(FitOptions{}.loss_scale_nT, kAutoLossScale);
  EXPECT_TRUE(FitOptions{}.auto_loss_scale());
  FitOptions fixed;
  fixed.loss_scale_nT = 25;
  EXPECT_FALSE(fixed.auto_loss_scale());
  std::string error;
  EXPECT_TRUE(fixed.is_valid(&error)) << error;
}

TEST(FitOptions, InvalidOptionsMakeFitThrowInvalidArgument) {
  FitOptions options;
  options.k_folds = 0;
  EXPECT_THROW(fit(testing::simulate(Simulation{}, 20, 0, 48), options), std::invalid_argument);
}

}  // namespace
}  // namespace rig::solver
