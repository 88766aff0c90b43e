#include "rig/db/fit_json.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rig::db
