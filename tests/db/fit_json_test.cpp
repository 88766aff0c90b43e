#include "rig/db/fit_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fit_fixture.h"
#include "rig/db/database.h"

namespace rig::db {
namespace {

using testing::expect_options_eq;
using testing::expect_result_eq;

using nlohmann::json;

TEST(FitJson, ResultWithEveryFieldSurvivesTextRoundTrip) {
  const auto original = testing::full_result();
  // Through text, as stored in SQLite.
  const auto back = fit_result_from_json(json::parse(to_json(original).dump()));
  expect_result_eq(original, back);
}

TEST(FitJson, ResultWithEmptyOptionalsRoundTrips) {
  solver::FitResult original;  // defaults: no decomposition, no test set, ...
  original.condition_number = std::numeric_limits<double>::quiet_NaN();
  const auto text = to_json(original).dump();
  const auto back = fit_result_from_json(json::parse(text));
  EXPECT_FALSE(back.decomposition);
  EXPECT_FALSE(back.test_set);
  EXPECT_FALSE(back.sphere_coverage);
  EXPECT_TRUE(std::isnan(back.condition_number));
  EXPECT_EQ(back.A, original.A);
}

TEST(FitJson, AbsentOptionalsReadAsEmpty) {
  auto j = to_json(solver::FitResult{});
  j.erase("decomposition");
  j.erase("test_set");
  EXPECT_FALSE(fit_result_from_json(j).decomposition);
}

TEST(FitJson, MatricesAreRowMajorAndEnumsAreStrings) {
  const auto j = to_json(testing::full_result());
  EXPECT_EQ(j.at("A").at(0).at(1).get<double>(), 1.2);  // row 0, column 1
  EXPECT_EQ(j.at("A").at(1).at(0).get<double>(), 1.4);
  EXPECT_EQ(j.at("model"), std::string(solver::to_string(solver::Model::kAffine)));
  EXPECT_EQ(j.at("readings").at(1).at("set"), "test");
  EXPECT_TRUE(j.at("readings").at(1).at("cv_after_nT").is_null());
}

TEST(FitJson, OptionsWithEveryFieldRoundTrip) {
  const auto original = testing::full_options();
  expect_options_eq(original, fit_options_from_json(json::parse(to_json(original).dump())));
  const solver::FitOptions defaults;
  const auto back = fit_options_from_json(to_json(defaults));
  EXPECT_FALSE(back.orthogonality);
  expect_options_eq(defaults, back);
}

TEST(FitJson, BadJsonIsADbErrorWithAMessage) {
  auto missing = to_json(testing::full_result());
  missing.erase("M");
  EXPECT_THROW(fit_result_from_json(missing), Error);
  try {
    fit_result_from_json(missing);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'M'"), std::string::npos) << e.what();
  }
  auto bad_model = to_json(testing::full_result());
  bad_model["model"] = "quadratic";
  try {
    fit_result_from_json(bad_model);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("quadratic"), std::string::npos) << e.what();
  }
  auto short_matrix = to_json(testing::full_result());
  short_matrix["A"] = json::array({json::array({1, 2, 3})});
  EXPECT_THROW(fit_result_from_json(short_matrix), Error);
  auto wrong_type = to_json(testing::full_options());
  wrong_type["k_folds"] = "ten";
  EXPECT_THROW(fit_options_from_json(wrong_type), Error);
  EXPECT_THROW(fit_options_from_json(json::array()), Error);
  EXPECT_THROW(fit_result_from_json(json("text")), Error);
}

// ---- the attitude model, plane scans, composition and lab-field estimates ----

using solver::Mat3;
using solver::Vec3;
using testing::matrix;

constexpr double kInf = std::numeric_limits<double>::infinity();

solver::LabField lab_field(double base) {
  return {Vec3(base - 17811.0, 24485.0 + 1.0 / 3.0, 35504.0), Vec3(0.5, 1e-300, base),
          "profile \"rig-sim\" [site]"};
}

solver::OrthogonalityResult orthogonality_result() {
  solver::OrthogonalityResult o;
  o.C = matrix(0.001);
  o.angles_deg = Vec3(0.3, -0.2, 1.0 / 7.0);
  o.angle_std_error_deg = Vec3(0.01, 0.02, 0.03);
  o.axis_angles_deg = Vec3(89.7, 90.2, 89.9);
  for (const char axis : {'x', 'z'}) {
    solver::ScanFit scan;
    scan.rotation_axis = axis;
    for (int k = 0; k < 3; ++k) {
      const double base = axis == 'x' ? 10.0 * k : -10.0 * k;
      scan.channels[static_cast<size_t>(k)] = {base + 0.1, base + 0.2,       base + 0.3, base + 0.4,
                                               base + 0.5, base + 1.0 / 3.0, 36 + k};
    }
    scan.distinct_angles = axis == 'x' ? 36 : 12;
    scan.largest_gap_deg = axis == 'x' ? 10.0 : 95.5;
    scan.hysteresis = {axis == 'x' ? 36 : 0, Vec3(1.5, 2.5, 3.5), Vec3(0.25, 0.5, 0.75),
                       axis == 'x' ? 3.5 : kInf, 0.5};
    o.scans.push_back(scan);
  }
  o.warnings = {"scan about z: largest gap 95.5 degrees", "no scan about y"};
  return o;
}

solver::Composition composition() {
  solver::Composition c;
  c.sensor_model = solver::Model::kScalar;
  c.sensor_source = "session 3 reference phase, model scalar";
  c.sensor_M = matrix(0.5);
  c.sensor_b = Vec3(35.25, -20.125, 15.0 / 7.0);
  c.M = matrix(0.25);
  c.b = Vec3(735.0, 480.0, -1e-12);
  const char* names[] = {"raw", "sensor", "carrier", "composed"};
  for (int k = 0; k < 4; ++k) {
    c.stages.push_back({names[k], testing::stats(1000.0 / (k + 1)), testing::stats(7.0 * k)});
  }
  return c;
}

solver::LabFieldEstimate lab_field_estimate() {
  solver::LabFieldEstimate e;
  e.lab_field = lab_field(2.0);
  e.n = 4;
  e.residual_nT = {1.0 / 3.0, 2.5, 0.0, 1e-300};
  e.rms_residual_nT = 1.2909944487358056;
  e.max_residual_nT = 2.5;
  e.rms_angle_deg = 0.0012;
  return e;
}

// full_result() with every new field set as well.
solver::FitResult result_with_every_field() {
  solver::FitResult r = testing::full_result();
  r.attitude = solver::AttitudeModel{
      lab_field(1.0), {matrix(0.9), 1.5000000000000002, Vec3(0.3, -0.5, 0.8)}, "+z,+x,+y"};
  r.orthogonality = orthogonality_result();
  r.composition = composition();
  r.lab_field_estimate = lab_field_estimate();
  return r;
}

solver::FitResult text_round_trip(const solver::FitResult& r) {
  return fit_result_from_json(json::parse(to_json(r).dump()));
}

void expect_lab_field_eq(const solver::LabField& a, const solver::LabField& b) {
  EXPECT_EQ(a.field_nT, b.field_nT);
  EXPECT_EQ(a.std_error_nT, b.std_error_nT);
  EXPECT_EQ(a.source, b.source);
}

void expect_sinusoid_eq(const solver::SinusoidFit& a, const solver::SinusoidFit& b) {
  EXPECT_EQ(a.offset_nT, b.offset_nT);
  EXPECT_EQ(a.amplitude_nT, b.amplitude_nT);
  EXPECT_EQ(a.phase_deg, b.phase_deg);
  EXPECT_EQ(a.amplitude_std_error_nT, b.amplitude_std_error_nT);
  EXPECT_EQ(a.phase_std_error_deg, b.phase_std_error_deg);
  EXPECT_EQ(a.rms_residual_nT, b.rms_residual_nT);
  EXPECT_EQ(a.n, b.n);
}

void expect_scan_eq(const solver::ScanFit& a, const solver::ScanFit& b) {
  EXPECT_EQ(a.rotation_axis, b.rotation_axis);
  for (size_t k = 0; k < 3; ++k) expect_sinusoid_eq(a.channels[k], b.channels[k]);
  EXPECT_EQ(a.distinct_angles, b.distinct_angles);
  EXPECT_EQ(a.largest_gap_deg, b.largest_gap_deg);
  EXPECT_EQ(a.hysteresis.pairs, b.hysteresis.pairs);
  EXPECT_EQ(a.hysteresis.max_abs_nT, b.hysteresis.max_abs_nT);
  EXPECT_EQ(a.hysteresis.rms_nT, b.hysteresis.rms_nT);
  EXPECT_EQ(a.hysteresis.max_abs_all_nT, b.hysteresis.max_abs_all_nT);
  EXPECT_EQ(a.hysteresis.rms_all_nT, b.hysteresis.rms_all_nT);
}

TEST(FitJson, AttitudeModelRoundTrips) {
  const auto original = result_with_every_field();
  const auto back = text_round_trip(original);
  ASSERT_TRUE(back.attitude);
  expect_lab_field_eq(original.attitude->lab_field, back.attitude->lab_field);
  EXPECT_EQ(back.attitude->frame.rotation, original.attitude->frame.rotation);
  EXPECT_EQ(back.attitude->frame.angle_deg, original.attitude->frame.angle_deg);
  EXPECT_EQ(back.attitude->frame.axis, original.attitude->frame.axis);
  EXPECT_EQ(back.attitude->chain, "+z,+x,+y");
  expect_result_eq(original, back);
}

TEST(FitJson, OrthogonalityResultRoundTripsWhole) {
  const auto original = result_with_every_field();
  const auto back = text_round_trip(original);
  ASSERT_TRUE(back.orthogonality);
  const auto& a = *original.orthogonality;
  const auto& b = *back.orthogonality;
  EXPECT_EQ(a.C, b.C);
  EXPECT_EQ(a.angles_deg, b.angles_deg);
  EXPECT_EQ(a.angle_std_error_deg, b.angle_std_error_deg);
  EXPECT_EQ(a.axis_angles_deg, b.axis_angles_deg);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (size_t i = 0; i < a.scans.size(); ++i) expect_scan_eq(a.scans[i], b.scans[i]);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(to_json(original).at("orthogonality").at("scans").at(1).at("rotation_axis"), "z");
}

TEST(FitJson, CompositionRoundTrips) {
  const auto original = result_with_every_field();
  const auto back = text_round_trip(original);
  ASSERT_TRUE(back.composition);
  const auto& a = *original.composition;
  const auto& b = *back.composition;
  EXPECT_EQ(a.sensor_model, b.sensor_model);
  EXPECT_EQ(a.sensor_source, b.sensor_source);
  EXPECT_EQ(a.sensor_M, b.sensor_M);
  EXPECT_EQ(a.sensor_b, b.sensor_b);
  EXPECT_EQ(a.M, b.M);
  EXPECT_EQ(a.b, b.b);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (size_t i = 0; i < a.stages.size(); ++i) {
    EXPECT_EQ(a.stages[i].name, b.stages[i].name);
    testing::expect_stats_eq(a.stages[i].fit, b.stages[i].fit);
    testing::expect_stats_eq(a.stages[i].test, b.stages[i].test);
  }
  EXPECT_EQ(to_json(original).at("composition").at("sensor_model"), "scalar");
}

TEST(FitJson, LabFieldEstimateRoundTrips) {
  const auto original = result_with_every_field();
  const auto back = text_round_trip(original);
  ASSERT_TRUE(back.lab_field_estimate);
  const auto& a = *original.lab_field_estimate;
  const auto& b = *back.lab_field_estimate;
  expect_lab_field_eq(a.lab_field, b.lab_field);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.residual_nT, b.residual_nT);
  EXPECT_EQ(a.rms_residual_nT, b.rms_residual_nT);
  EXPECT_EQ(a.max_residual_nT, b.max_residual_nT);
  EXPECT_EQ(a.rms_angle_deg, b.rms_angle_deg);
}

TEST(FitJson, ResultWithEveryFieldReserialisesToTheSameJson) {
  const auto original = result_with_every_field();
  EXPECT_EQ(to_json(text_round_trip(original)), to_json(original));
}

TEST(FitJson, NonFiniteValuesInTheNewFieldsSurvive) {
  auto original = result_with_every_field();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  original.attitude->frame.angle_deg = nan;
  original.orthogonality->angle_std_error_deg(1) = nan;
  original.composition->stages[3].test.rms = -kInf;
  original.lab_field_estimate->residual_nT[2] = nan;
  const auto j = to_json(original);
  EXPECT_EQ(j.at("attitude").at("frame").at("angle_deg"), "NaN");
  EXPECT_EQ(j.at("lab_field_estimate").at("residual_nT").at(2), "NaN");
  const auto back = text_round_trip(original);
  EXPECT_TRUE(std::isnan(back.attitude->frame.angle_deg));
  EXPECT_TRUE(std::isnan(back.orthogonality->angle_std_error_deg(1)));
  EXPECT_EQ(back.composition->stages[3].test.rms, -kInf);
  EXPECT_TRUE(std::isnan(back.lab_field_estimate->residual_nT[2]));
  EXPECT_EQ(to_json(back), j);
}

TEST(FitJson, AbsentNewFieldsAreWrittenAsNull) {
  const auto j = to_json(testing::full_result());
  for (const char* key : {"attitude", "orthogonality", "composition", "lab_field_estimate"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j.at(key).is_null()) << key;
  }
  EXPECT_TRUE(to_json(solver::FitOptions{}).at("lab_field").is_null());
  EXPECT_EQ(to_json(solver::FitOptions{}).at("orthogonality_source"), "");
}

TEST(FitJson, OptionsWithTheLabFieldAndTheOrthogonalitySourceRoundTrip) {
  auto original = testing::full_options();
  original.model = solver::Model::kAttitude;
  original.orthogonality_source = "session 3 fit 7";
  original.lab_field = lab_field(3.0);
  const auto back = fit_options_from_json(json::parse(to_json(original).dump()));
  expect_options_eq(original, back);
  EXPECT_EQ(back.orthogonality_source, "session 3 fit 7");
  ASSERT_TRUE(back.lab_field);
  expect_lab_field_eq(*original.lab_field, *back.lab_field);
  EXPECT_EQ(to_json(back), to_json(original));
}

TEST(FitJson, FitsStoredBeforeTheNewFieldsStillRead) {
  // As the previous version wrote them: no attitude, orthogonality, composition,
  // lab_field_estimate, orthogonality_source or lab_field keys at all.
  auto old_result = to_json(testing::full_result());
  for (const char* key : {"attitude", "orthogonality", "composition", "lab_field_estimate"}) {
    old_result.erase(key);
  }
  const auto back = fit_result_from_json(old_result);
  expect_result_eq(testing::full_result(), back);
  EXPECT_FALSE(back.attitude);
  EXPECT_FALSE(back.orthogonality);
  EXPECT_FALSE(back.composition);
  EXPECT_FALSE(back.lab_field_estimate);

  const auto old_options = json::parse(R"({"model": "affine", "loss": "l2",
      "loss_scale_nT": 100.0, "outlier_threshold": 4.0, "orthogonality": null,
      "cross_validate": true, "leave_one_out_max": 2000, "k_folds": 10,
      "condition_warning": 1000.0, "max_iterations": 500})");
  const auto options = fit_options_from_json(old_options);
  solver::FitOptions fixed_100;  // stored before the automatic scale: a fixed 100 nT
  fixed_100.loss_scale_nT = 100.0;
  expect_options_eq(fixed_100, options);
  EXPECT_TRUE(options.orthogonality_source.empty());
  EXPECT_FALSE(options.lab_field);
}

TEST(FitJson, BadNewFieldsAreADbError) {
  auto long_axis = to_json(result_with_every_field());
  long_axis["orthogonality"]["scans"][0]["rotation_axis"] = "xy";
  EXPECT_THROW(fit_result_from_json(long_axis), Error);
  auto two_channels = to_json(result_with_every_field());
  two_channels["orthogonality"]["scans"][0]["channels"].erase(0);
  EXPECT_THROW(fit_result_from_json(two_channels), Error);
  auto bad_model = to_json(result_with_every_field());
  bad_model["composition"]["sensor_model"] = "quadratic";
  EXPECT_THROW(fit_result_from_json(bad_model), Error);
  auto no_source = to_json(result_with_every_field());
  no_source["attitude"]["lab_field"].erase("source");
  EXPECT_THROW(fit_result_from_json(no_source), Error);
  auto bad_residuals = to_json(result_with_every_field());
  bad_residuals["lab_field_estimate"]["residual_nT"] = "many";
  EXPECT_THROW(fit_result_from_json(bad_residuals), Error);
}

}  // namespace
}  // namespace rig::db
