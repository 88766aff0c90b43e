// `rig fit --thermal` (issue 31, item 4) on runs at temperature points against the simulator's
// chamber over Modbus (a quick chamber: lags of seconds, a steep ramp), through rig::app as the
// command line calls it: the tempcos recovered within their standard errors, the fit stored and
// read back whole, leave-one-temperature-out telling a quadratic truth fitted as linear, and
// the fit evaluated on another session at its temperature (--test-session).
#include <gtest/gtest.h>

#include "app_test_util.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/session_fit.h"
#include "sanitizers.h"
#include "thermal_run.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

class ThermalFit : public ::testing::Test {
 protected:
  int64_t run_points(const std::string& points, bool bent, std::uint64_t seed) {
    return run_thermal_points(store_, dir_.path(), points, bent, seed);
  }
  int64_t run_points_drifting(const std::string& points, const drivers::LabDriftOptions& drift) {
    return run_thermal_points(store_, dir_.path(), points, false, 3, drift);
  }

  FitRequest request(const std::string& order) {
    FitChoices choices;
    choices.thermal = order;
    return fit_request(choices, store_.session(1));
  }

  static bool says(const solver::FitResult& r, const std::string& words) {
    for (const auto& w : r.warnings)
      if (w.find(words) != std::string::npos) return true;
    return false;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
};

TEST_F(ThermalFit, RecoversTheTempcosWithinTheirStandardErrorsAndStoresTheModel) {
  const drivers::MagneticTruth truth = thermal_truth(false);
  const int64_t id = run_points("-20, 20, 60", false, 7);
  const Report report = fit_and_store(store_, id, request("linear"));
  const solver::FitResult& r = report.fit.result;
  ASSERT_TRUE(r.thermal);
  const solver::ThermalFit& t = r.thermal->fit;
  EXPECT_EQ(t.order, solver::ThermalOrder::kLinear);
  EXPECT_EQ(t.t0_c, 20.0);
  EXPECT_EQ(r.thermal->points_c, (std::vector<double>{-20.0, 20.0, 60.0}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(t.b1(i) - truth.offset_tempco_nt_c(i)), 4.0 * t.b1_se(i)) << "axis " << i;
    EXPECT_LT(std::abs(t.s1(i) - truth.scale_tempco_per_c(i)), 4.0 * t.s1_se(i)) << "axis " << i;
    EXPECT_LT(t.b1_se(i), 0.1);  // resolved: 2 nT/C known to a few percent
  }
  // The readings corrected at their own temperatures, to the noise of a step's mean.
  EXPECT_LT(r.fit_set.after.rms, 2.0);
  EXPECT_GT(r.fit_set.before.rms, 20.0 * r.fit_set.after.rms);
  // Three points: each left out and predicted from a line through the other two.
  EXPECT_EQ(r.cross_validation_method, "leave-one-temperature-out");
  ASSERT_TRUE(r.cross_validation);
  EXPECT_TRUE(says(r, "each temperature point left out and predicted from the others (linear)"));
  EXPECT_TRUE(says(r, "quadratic is not cross-validated: it needs 4 temperature points"));
  EXPECT_EQ(report.fit.options.thermal, solver::ThermalOrder::kLinear);
  // Read back as stored: the model and its choice whole.
  const db::FitRecord stored = store_.fit(id, report.fit.id, db::FitReadings::kWith);
  ASSERT_TRUE(stored.result.thermal);
  EXPECT_EQ(stored.options.thermal, solver::ThermalOrder::kLinear);
  EXPECT_EQ(stored.result.thermal->fit.b1, t.b1);
  EXPECT_EQ(stored.result.thermal->fit.s1_se, t.s1_se);
  EXPECT_EQ(stored.result.thermal->choice.reason, r.thermal->choice.reason);
  ASSERT_EQ(stored.result.readings.size(), r.readings.size());
  EXPECT_EQ(stored.result.readings[5].after_nT, r.readings[5].after_nT);
}

TEST_F(ThermalFit, AQuadraticTruthFittedAsLinearIsDetectedAndTheQuadraticRecoversIt) {
  const drivers::MagneticTruth truth = thermal_truth(true);
  const int64_t id = run_points("-20, 0, 20, 40, 60", true, 11);
  const SessionFit linear = fit_session(store_, id, request("linear"));
  ASSERT_TRUE(linear.result.thermal);
  EXPECT_EQ(linear.result.thermal->choice.order, solver::ThermalOrder::kQuadratic)
      << linear.result.thermal->choice.reason;
  EXPECT_TRUE(says(linear.result, "but leave-one-temperature-out prefers quadratic"));
  EXPECT_TRUE(says(linear.result, "the offsets bend with temperature"));
  const SessionFit quadratic = fit_session(store_, id, request("quadratic"));
  const solver::ThermalFit& t = quadratic.result.thermal->fit;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(t.b2(i) - truth.offset_tempco2_nt_c2(i)), 4.0 * t.b2_se(i)) << i;
    EXPECT_LT(std::abs(t.b1(i) - truth.offset_tempco_nt_c(i)), 4.0 * t.b1_se(i)) << i;
    EXPECT_LT(std::abs(t.s1(i) - truth.scale_tempco_per_c(i)), 4.0 * t.s1_se(i)) << i;
  }
  EXPECT_FALSE(says(quadratic.result, "prefers"));
  ASSERT_TRUE(linear.result.cross_validation && quadratic.result.cross_validation);
  EXPECT_LT(quadratic.result.cross_validation->after.rms,
            0.5 * linear.result.cross_validation->after.rms);
}

TEST_F(ThermalFit, ATestSessionIsCorrectedAtItsOwnTemperature) {
  const int64_t cal = run_points("-20, 20, 60", false, 5);
  const int64_t at40 = run_points("40", false, 6);
  FitRequest thermal = request("linear");
  thermal.test_session = at40;
  const SessionFit across = fit_session(store_, cal, thermal);
  ASSERT_TRUE(across.result.test_set);
  EXPECT_EQ(across.result.test_set->after.n, 12);
  EXPECT_TRUE(says(across.result, "test set: session " + std::to_string(at40) + "'s 12 readings"));
  // The same session fitted at one temperature (every point together, no tempco) misses 40 C.
  FitRequest flat = fit_request({}, store_.session(cal));
  flat.test_session = at40;
  const SessionFit one = fit_session(store_, cal, flat);
  ASSERT_TRUE(one.result.test_set);
  EXPECT_LT(across.result.test_set->after.rms, 2.0);
  EXPECT_GT(one.result.test_set->after.rms, 3.0 * across.result.test_set->after.rms);
}

// The scalar model's thermal form: the same run's one phase against the site's total field
// only, o1 and s1 recovered within their standard errors, stored and read back as scalar.
TEST_F(ThermalFit, TheScalarModelRecoversTheTempcosFromTheTotalFieldAlone) {
  const drivers::MagneticTruth truth = thermal_truth(false);
  const int64_t id = run_points("-20, 20, 60", false, 7);
  FitChoices choices;
  choices.thermal = "linear";
  choices.model = "scalar";
  const Report report = fit_and_store(store_, id, fit_request(choices, store_.session(id)));
  const solver::FitResult& r = report.fit.result;
  EXPECT_EQ(r.model, solver::Model::kScalar);
  ASSERT_TRUE(r.thermal);
  const solver::ThermalFit& t = r.thermal->fit;
  EXPECT_EQ(t.form, solver::ThermalForm::kTotal);
  EXPECT_EQ(t.t0_c, 20.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(t.b1(i) - truth.offset_tempco_nt_c(i)), 4.0 * t.b1_se(i)) << "axis " << i;
    EXPECT_LT(std::abs(t.s1(i) - truth.scale_tempco_per_c(i)), 4.0 * t.s1_se(i)) << "axis " << i;
    EXPECT_LT(t.b1_se(i), 0.2);
  }
  EXPECT_EQ(r.parameters.front().name, "M11");  // the scalar model's M, upper triangular
  EXPECT_LT(r.fit_set.after.rms, 2.0);
  EXPECT_GT(r.fit_set.before.rms, 10.0 * r.fit_set.after.rms);
  EXPECT_EQ(r.cross_validation_method, "leave-one-temperature-out");
  ASSERT_TRUE(r.cross_validation);
  EXPECT_LT(r.cross_validation->after.rms, 3.0);
  const auto stored = store_.fits(id).back().result;
  ASSERT_TRUE(stored.thermal);
  EXPECT_EQ(stored.thermal->fit.form, solver::ThermalForm::kTotal);
  EXPECT_EQ(stored.thermal->fit.s1, t.s1);
}

// The attitude model across temperature on a day whose lab field walked, with the reference
// magnetometer logged: the fit sees the field through the reference's variation (as the
// non-thermal attitude fit does) and is better than without it.
TEST_F(ThermalFit, TheAttitudeModelAcrossTemperatureTakesTheLabFieldsDrift) {
#if RIG_UNDER_ASAN
  GTEST_SKIP() << "the walk before the first reference sample grows with ASan's slowdown";
#endif
  drivers::LabDriftOptions drift;
  drift.walk_nt_per_sqrt_min = 20.0;
  const int64_t id = run_points_drifting("-20, 20, 60", drift);
  FitRequest corrected = request("linear");
  FitRequest uncorrected = corrected;
  uncorrected.drift = DriftChoice::kNone;
  const SessionFit with = fit_session(store_, id, corrected);
  const SessionFit without = fit_session(store_, id, uncorrected);
  EXPECT_TRUE(says(with.result, "drift: corrected by the reference magnetometer"));
  EXPECT_TRUE(says(without.result, "no correction was applied"));
  // Better, not by a set factor: the walk between the simulator's start and the run's first
  // reference sample stays in both fits (the site's field is the field then), and it grows with
  // the machine's load (3 nT RMS corrected alone, 17 nT beside a build); the walk during the
  // run's soaks is what the reference takes out. Without the variation the two are equal.
  EXPECT_LT(with.result.fit_set.after.rms, without.result.fit_set.after.rms);
}

TEST_F(ThermalFit, TheOrthogonalityModelAcrossTemperatureIsRefused) {
  run_points("20", false, 1);
  FitChoices choices;
  choices.thermal = "linear";
  choices.model = "orthogonality";
  EXPECT_THROW(fit_request(choices, store_.session(1)), std::invalid_argument);
}

}  // namespace
}  // namespace rig::app::testing
