// The design prediction (prediction.h) against the spread of the solver's own fits of
// simulated designs: the standard errors a design predicts are those its fits show, within
// 20 % (issue 27), for the paired affine model (errors in variables), the one-sided affine
// model (the attitude model's reference), and the scalar model. Seeded; a few hundred small fits.
#include "rig/solver/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rig/solver/data_error.h"
#include "rig/solver/fit.h"
#include "sphere_simulation.h"

namespace rig::solver {
namespace {

constexpr double kField_nT = 50000;
constexpr int kReplicas = 400;

std::vector<DesignPoint> sphere_design(int n, int samples) {
  std::vector<DesignPoint> points;
  const auto directions = testing::fibonacci_sphere(n);
  for (std::size_t i = 0; i < directions.size(); ++i)
    points.push_back(
        {kField_nT * directions[i], i % 4 == 3 ? ReadingSet::kTest : ReadingSet::kFit, samples});
  return points;
}

SampleNoise the_noise() { return {Vec3(1.5, 2.0, 1.0), Vec3(0.1, 0.2, 0.0)}; }

Vec3 noise_of_mean(std::mt19937& rng, const SampleNoise& noise, int samples) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 sigma = noise.of_mean(samples);
  return Vec3(sigma(0) * normal(rng), sigma(1) * normal(rng), sigma(2) * normal(rng));
}

// The standard deviation of each parameter over the replicas' fits.
std::vector<double> spread(const std::vector<std::vector<double>>& values) {
  std::vector<double> sd(values.front().size(), 0.0);
  for (std::size_t k = 0; k < sd.size(); ++k) {
    double mean = 0, squares = 0;
    for (const auto& v : values) mean += v[k];
    mean /= values.size();
    for (const auto& v : values) squares += (v[k] - mean) * (v[k] - mean);
    sd[k] = std::sqrt(squares / (values.size() - 1));
  }
  return sd;
}

// The fits count attitudes as distinct by their angles; the design's fields are given directly.
Attitude distinct(std::size_t i) { return {static_cast<double>(i), 0, 0}; }

FitOptions options_for(Model model) {
  FitOptions options;
  options.model = model;
  options.cross_validate = false;
  return options;
}

const Mat3 kTrueA =
    (Mat3() << 1.002, 0.001, -0.0005, 0.0003, 0.998, 0.0008, -0.001, 0.0004, 1.001).finished();
const Vec3 kTrueB(180.0, -95.0, 40.0);

// Replicas of an affine design: Fm = A F + b + e_m, and the reference the true F, plus e_r
// when it is a reading of its own. Returns each replica's fit.
std::vector<FitResult> affine_replicas(const std::vector<DesignPoint>& design, bool noisy_reference,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<FitResult> out;
  for (int r = 0; r < kReplicas; ++r) {
    std::vector<ReadingPair> pairs;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const DesignPoint& p = design[i];
      const Vec3 measured =
          kTrueA * p.field_nT + kTrueB + noise_of_mean(rng, the_noise(), p.samples);
      const Vec3 reference =
          p.field_nT +
          (noisy_reference ? noise_of_mean(rng, the_noise(), p.samples) : Vec3::Zero());
      pairs.push_back(
          make_vector_pair("p" + std::to_string(i), p.set, distinct(i), reference, measured));
    }
    out.push_back(solver::fit(pairs, options_for(Model::kAffine)));
  }
  return out;
}

// Each replica's parameters (A11..A33, b1..b3).
std::vector<std::vector<double>> affine_fits(const std::vector<DesignPoint>& design,
                                             bool noisy_reference, unsigned seed) {
  std::vector<std::vector<double>> out;
  for (const FitResult& fit : affine_replicas(design, noisy_reference, seed)) {
    std::vector<double> values;
    for (const Parameter& q : fit.parameters) values.push_back(q.value);
    out.push_back(values);
  }
  return out;
}

void expect_within_20_percent(const Prediction& predicted, const std::vector<double>& observed) {
  ASSERT_EQ(predicted.parameters.size(), observed.size());
  for (std::size_t k = 0; k < observed.size(); ++k) {
    EXPECT_NEAR(observed[k] / predicted.parameters[k].std_error, 1.0, 0.2)
        << predicted.parameters[k].name << ": predicted " << predicted.parameters[k].std_error
        << ", the fits spread " << observed[k];
  }
}

TEST(Prediction, PairedAffineStandardErrorsAreTheFitsSpreadWithTheReferencesNoise) {
  const std::vector<DesignPoint> design = sphere_design(24, 10);
  const Prediction predicted = predict_uncertainty(Model::kAffine, design, {the_noise(), true});
  expect_within_20_percent(predicted, spread(affine_fits(design, true, 27)));
  // b in nT, A dimensionless: about 0.5 nT and 1e-5 for this design and noise.
  EXPECT_GT(predicted.parameters[9].std_error, 0.1);
  EXPECT_LT(predicted.parameters[9].std_error, 2.0);
}

TEST(Prediction, NoiselessReferencesGiveTheOneSidedFormula) {
  const std::vector<DesignPoint> design = sphere_design(24, 10);
  const Prediction one_sided = predict_uncertainty(Model::kAffine, design, {the_noise(), false});
  const Prediction paired = predict_uncertainty(Model::kAffine, design, {the_noise(), true});
  for (std::size_t k = 0; k < one_sided.parameters.size(); ++k) {
    // The reference's noise is the reading's own, so the paired variance is twice the one-sided.
    EXPECT_NEAR(paired.parameters[k].std_error / one_sided.parameters[k].std_error, std::sqrt(2.0),
                1e-9);
  }
  expect_within_20_percent(one_sided, spread(affine_fits(design, false, 28)));
}

TEST(Prediction, MoreSamplesHelpDownToTheAveragingFloor) {
  const std::vector<DesignPoint> few = sphere_design(24, 10);
  const std::vector<DesignPoint> many = sphere_design(24, 100000000);
  const SampleNoise floor_only{Vec3(1.5, 2.0, 1.0), Vec3(0.1, 0.2, 0.05)};
  const Prediction a = predict_uncertainty(Model::kAffine, few, {floor_only, false});
  const Prediction b = predict_uncertainty(Model::kAffine, many, {floor_only, false});
  EXPECT_LT(b.parameters[9].std_error, a.parameters[9].std_error);
  // At 10^8 samples the mean's sigma is the floor's, to 1e-4.
  const Prediction at_floor = predict_uncertainty(Model::kAffine, sphere_design(24, 1),
                                                  {{Vec3(0.1, 0.2, 0.05), Vec3::Zero()}, false});
  EXPECT_NEAR(b.parameters[9].std_error / at_floor.parameters[9].std_error, 1.0, 1e-4);
}

TEST(Prediction, AttitudeInstallationAnglesAreTheSpreadOfAsAntisymmetricPart) {
  const std::vector<DesignPoint> design = sphere_design(24, 10);
  const Prediction predicted = predict_uncertainty(Model::kAttitude, design, {the_noise(), false});
  ASSERT_TRUE(predicted.installation_angle_std_error_arcsec);
  std::vector<std::vector<double>> angles;
  for (const auto& v : affine_fits(design, false, 29)) {
    const auto a = [&](int j, int k) { return v[3 * j + k]; };
    const double to_arcsec = 180.0 * 3600.0 / 3.14159265358979323846;
    angles.push_back({(a(2, 1) - a(1, 2)) / 2 * to_arcsec, (a(0, 2) - a(2, 0)) / 2 * to_arcsec,
                      (a(1, 0) - a(0, 1)) / 2 * to_arcsec});
  }
  const std::vector<double> observed = spread(angles);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(observed[k] / (*predicted.installation_angle_std_error_arcsec)(k), 1.0, 0.2) << k;
}

TEST(Prediction, ScalarStandardErrorsAreTheFitsSpread) {
  const std::vector<DesignPoint> design = sphere_design(24, 10);
  const Prediction predicted = predict_uncertainty(Model::kScalar, design, {the_noise(), false});
  const Mat3 M = (Mat3() << 1.003, 0.002, -0.001, 0, 0.997, 0.0015, 0, 0, 1.002).finished();
  const Mat3 M_inverse = M.inverse();
  std::mt19937 rng(30);
  std::vector<std::vector<double>> fits;
  for (int r = 0; r < kReplicas; ++r) {
    std::vector<ReadingPair> pairs;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const DesignPoint& p = design[i];
      const Vec3 measured =
          M_inverse * p.field_nT + kTrueB + noise_of_mean(rng, the_noise(), p.samples);
      pairs.push_back(
          make_scalar_pair("p" + std::to_string(i), p.set, distinct(i), kField_nT, measured));
    }
    std::vector<double> values;
    for (const Parameter& q : solver::fit(pairs, options_for(Model::kScalar)).parameters)
      values.push_back(q.value);
    fits.push_back(values);
  }
  expect_within_20_percent(predicted, spread(fits));
}

TEST(Prediction, TestAfterRmsIsTheTestReadingsSpreadAfterCorrection) {
  const std::vector<DesignPoint> design = sphere_design(24, 10);
  const Prediction predicted = predict_uncertainty(Model::kAffine, design, {the_noise(), true});
  ASSERT_TRUE(predicted.test_after_rms_nT);
  double squares = 0;
  int n = 0;
  for (const FitResult& fit : affine_replicas(design, true, 31)) {
    for (const ReadingResult& x : fit.readings) {
      if (x.set != ReadingSet::kTest) continue;
      squares += x.after_nT * x.after_nT;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(squares / n) / *predicted.test_after_rms_nT, 1.0, 0.2);
}

TEST(Prediction, ADesignInOnePlaneIsRefused) {
  std::vector<DesignPoint> flat;
  for (int i = 0; i < 12; ++i) {
    const double a = i * 0.5;
    flat.push_back({kField_nT * Vec3(std::cos(a), std::sin(a), 0), ReadingSet::kFit, 10});
  }
  EXPECT_THROW(predict_uncertainty(Model::kAffine, flat, {the_noise(), false}), DataError);
  EXPECT_THROW(predict_uncertainty(Model::kOrthogonality, flat, {the_noise(), false}),
               std::invalid_argument);
  EXPECT_THROW(predict_uncertainty(Model::kAffine, sphere_design(24, 10),
                                   {{Vec3(0, 1, 1), Vec3::Zero()}, false}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rig::solver
