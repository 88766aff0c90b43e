// Issue 31, item 4: the affine model across temperature (rig/solver/thermal.h) on seeded
// synthetic readings of the simulator's truth: o(T) = o0 + o1 dT + o2 dT^2, S(T) = S0 (1 + s1 dT),
// a carrier-free sensor (A = S0 C, b = o).
#include "rig/solver/thermal.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "rig/solver/data_error.h"

namespace rig::solver {
namespace {

struct Truth {
  Mat3 a;  // S0 C
  Vec3 o0{35.0, -20.0, 15.0}, o1{2.0, -1.5, 0.8}, o2{0.0, 0.0, 0.0};
  Vec3 s1{30e-6, -20e-6, 10e-6};
  double t0 = 20.0;
  Truth() {
    Mat3 c;
    c << 1.0, 0.0, 0.0, 0.0009, 1.0, 0.0, -0.0005, 0.0007, 1.0;
    a = Vec3(1.002, 0.998, 1.001).asDiagonal() * c;
  }
  Vec3 measure(const Vec3& f, double t) const {
    const double dt = t - t0;
    return (Vec3::Ones() + dt * s1).asDiagonal() * (a * f) + o0 + dt * o1 + dt * dt * o2;
  }
};

// 14 attitudes at each point: the lab field seen from spread directions; each reading a step's
// mean (0.5 nT per axis), its temperature within the soak band.
std::vector<ThermalReading> readings(const Truth& truth, const std::vector<double>& points,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Vec3 lab(-17811.0, 24485.0, 35504.0);
  std::vector<ThermalReading> out;
  for (double point : points) {
    for (int k = 0; k < 14; ++k) {
      const Vec3 axis = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
      const Mat3 r = Eigen::AngleAxisd(3.0 * unit(rng), axis).toRotationMatrix();
      ThermalReading x;
      x.reference_nT = r.transpose() * lab;
      x.temperature_c = point + 0.05 * unit(rng);
      x.point_c = point;
      x.measured_nT = truth.measure(x.reference_nT, x.temperature_c) +
                      0.5 * Vec3(unit(rng), unit(rng), unit(rng));
      out.push_back(x);
    }
  }
  return out;
}

// o1 and s1 over 20 seeds at -20, 20, 60 C, each within 4 of its standard errors, and the
// standard errors the spread: the mean z^2 is 1 for honest ones. The fit's RMS within
// `rms_tolerance` of `rms_expected`: the 0.5 nT noise of an axis residual (vector form) or of one
// |F^| - |F| a reading (total form), less what the parameters take of it.
void expect_tempcos_recovered(ThermalForm form, double rms_expected, double rms_tolerance) {
  const Truth truth;
  double z2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ThermalFit fit =
        fit_thermal(readings(truth, {-20.0, 20.0, 60.0}, seed), ThermalOrder::kLinear, 20.0, form);
    for (Eigen::Index i = 0; i < 3; ++i) {
      const double zo = (fit.b1(i) - truth.o1(i)) / fit.b1_se(i);
      const double zs = (fit.s1(i) - truth.s1(i)) / fit.s1_se(i);
      EXPECT_LT(std::abs(zo), 4.0) << "seed " << seed << " axis " << i;
      EXPECT_LT(std::abs(zs), 4.0) << "seed " << seed << " axis " << i;
      z2 += zo * zo + zs * zs;
      n += 2;
    }
    EXPECT_NEAR(fit.rms_nT, rms_expected, rms_tolerance) << "seed " << seed;
  }
  EXPECT_GT(z2 / n, 0.5);
  EXPECT_LT(z2 / n, 1.6);
}

TEST(ThermalModel, RecoversOffsetAndScaleTempcosWithinTheirStandardErrors) {
  expect_tempcos_recovered(ThermalForm::kVector, 0.5, 0.15);
}

TEST(ThermalModel, RecoversTheOffsetsCurvatureWithinItsStandardError) {
  Truth truth;
  truth.o2 = {0.02, -0.015, 0.01};
  double z2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ThermalFit fit = fit_thermal(readings(truth, {-20.0, 0.0, 20.0, 40.0, 60.0}, seed),
                                       ThermalOrder::kQuadratic, 20.0);
    for (Eigen::Index i = 0; i < 3; ++i) {
      const double z = (fit.b2(i) - truth.o2(i)) / fit.b2_se(i);
      EXPECT_LT(std::abs(z), 4.0) << "seed " << seed << " axis " << i;
      z2 += z * z;
      ++n;
    }
  }
  EXPECT_GT(z2 / n, 0.4);
  EXPECT_LT(z2 / n, 1.8);
}

TEST(ThermalModel, CorrectsAnUnseenTemperatureToTheNoise) {
  const Truth truth;
  const ThermalFit fit =
      fit_thermal(readings(truth, {-20.0, 20.0, 60.0}, 3), ThermalOrder::kLinear, 20.0);
  double worst = 0.0;
  for (const auto& r : readings(truth, {40.0}, 99)) {
    worst = std::max(worst, std::abs(fit.correct(r.measured_nT, r.temperature_c).norm() -
                                     r.reference_nT.norm()));
  }
  EXPECT_LT(worst, 3.0);  // 0.5 nT a reading: a few sigma of |F|
}

TEST(ThermalModel, CrossValidationPrefersQuadraticOnAQuadraticTruthAndSaysWhy) {
  Truth truth;
  truth.o2 = {0.02, -0.015, 0.01};  // 8 nT of bend at the ends of -20..60
  const auto data = readings(truth, {-20.0, 0.0, 20.0, 40.0, 60.0}, 5);
  const ThermalChoice choice = choose_thermal_order(data, 20.0);
  EXPECT_EQ(choice.order, ThermalOrder::kQuadratic) << choice.reason;
  ASSERT_TRUE(choice.linear && choice.quadratic);
  EXPECT_LT(choice.quadratic->rms_nT, 0.5 * choice.linear->rms_nT);
  EXPECT_NE(choice.reason.find("quadratic: it predicts each temperature point left out"),
            std::string::npos)
      << choice.reason;
  ASSERT_EQ(choice.linear->points.size(), 5u);
  // On a linear truth it keeps linear, and says the curvature is not resolved.
  const ThermalChoice straight =
      choose_thermal_order(readings(Truth(), {-20.0, 0.0, 20.0, 40.0, 60.0}, 5), 20.0);
  EXPECT_EQ(straight.order, ThermalOrder::kLinear) << straight.reason;
  EXPECT_NE(straight.reason.find("not resolved"), std::string::npos) << straight.reason;
}

TEST(ThermalModel, RefusesTooFewTemperaturePoints) {
  const Truth truth;
  EXPECT_THROW(fit_thermal(readings(truth, {20.0}, 1), ThermalOrder::kLinear, 20.0), DataError);
  EXPECT_THROW(fit_thermal(readings(truth, {-20.0, 60.0}, 1), ThermalOrder::kQuadratic, 20.0),
               DataError);
  const ThermalChoice three = choose_thermal_order(readings(truth, {-20.0, 20.0, 60.0}, 1), 20.0);
  EXPECT_EQ(three.order, ThermalOrder::kLinear);
  EXPECT_NE(three.reason.find("needs 4 temperature points"), std::string::npos) << three.reason;
}

// The scalar model's thermal form (total field only): on noise-free readings it is exactly the
// truth, M0^T M0 = (S0 C)^-T (S0 C)^-1 (M0 is fixed only up to a rotation), b and s1 as given.
TEST(ThermalScalarModel, IsExactOnNoiseFreeReadings) {
  Truth truth;
  truth.o2 = {0.02, -0.015, 0.01};
  auto data = readings(truth, {-20.0, 0.0, 20.0, 40.0, 60.0}, 11);
  for (auto& r : data) r.measured_nT = truth.measure(r.reference_nT, r.temperature_c);
  const ThermalFit fit = fit_thermal(data, ThermalOrder::kQuadratic, 20.0, ThermalForm::kTotal);
  EXPECT_EQ(fit.form, ThermalForm::kTotal);
  const Mat3 m0 = fit.a.inverse(), truth_m = truth.a.inverse();
  EXPECT_LT((m0.transpose() * m0 - truth_m.transpose() * truth_m).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((fit.b0 - truth.o0).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((fit.b1 - truth.o1).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((fit.b2 - truth.o2).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((fit.s1 - truth.s1).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT(fit.rms_nT, 1e-6);
}

TEST(ThermalScalarModel, RecoversOffsetAndScaleTempcosWithinTheirStandardErrors) {
  // 42 totals less 15 parameters: 0.5 sqrt(27 / 42) = 0.40 nT expected (the seeds give 0.34 to
  // 0.61 here; an AddressSanitizer build drew 0.28 for one, which a centre of 0.5 refused).
  expect_tempcos_recovered(ThermalForm::kTotal, 0.40, 0.25);
}

TEST(ThermalScalarModel, CrossValidationLeavesOneTemperatureOutAndPrefersQuadraticWhenBent) {
  Truth truth;
  truth.o2 = {0.02, -0.015, 0.01};
  const ThermalChoice choice = choose_thermal_order(
      readings(truth, {-20.0, 0.0, 20.0, 40.0, 60.0}, 5), 20.0, ThermalForm::kTotal);
  EXPECT_EQ(choice.order, ThermalOrder::kQuadratic) << choice.reason;
  ASSERT_TRUE(choice.linear && choice.quadratic);
  ASSERT_EQ(choice.quadratic->points.size(), 5u);
  EXPECT_LT(choice.quadratic->rms_nT, 1.0);
}

}  // namespace
}  // namespace rig::solver
