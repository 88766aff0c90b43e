#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "rig/app/export_formats.h"
#include "rig/app/fit_request.h"
#include "rig/app/profiles.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

class AppFit : public ::testing::Test {
 protected:
  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  int64_t session_ = import_paper(store_);
  drivers::RigProfile profile_ = load_rig_profile({});
};

TEST_F(AppFit, FitsStoresAndReturnsTheReportOfTheStoredFit) {
  const FitRequest request = fit_request({}, store_.session(session_));
  const Report report = fit_and_store(store_, session_, request, profile_);
  EXPECT_EQ(report.fit.id, 1);
  EXPECT_EQ(report.session.latest_fit, 1);
  ASSERT_EQ(report.fit.result.readings.size(), 8u);
  // The paper's Table 1 fit (README, "The paper's data"): 155.9 nT rms after.
  EXPECT_NEAR(report.fit.result.fit_set.after.rms, 155.9, 0.1);
  const Report again = load_report(store_, session_);
  EXPECT_EQ(report_json(again), report_json(report));
  EXPECT_EQ(report_json(report)["fit"], 1);
}

TEST_F(AppFit, RefusesOptionsTheModelWouldIgnoreAndUnknownNames) {
  const db::SessionRecord session = store_.session(session_);
  FitChoices phase;
  phase.phase = "carrier";
  EXPECT_THROW(fit_request(phase, session), std::invalid_argument);
  FitChoices model;
  model.model = "quadratic";
  EXPECT_THROW(fit_request(model, session), std::invalid_argument);
  FitChoices chain;
  chain.model = "attitude";
  chain.chain = "+z,+z,+y";  // two links about one axis: no chain
  EXPECT_THROW(fit_request(chain, session), std::invalid_argument);
}

TEST_F(AppFit, ExportsTheSameCorrectionInEveryFormat) {
  const Report report = fit_and_store(store_, session_, fit_request({}, store_.session(session_)),
                                      profile_);
  const nlohmann::json json = nlohmann::json::parse(render_export(report, ExportFormat::kJson));
  EXPECT_EQ(json["format"], "rig-calibration");
  const double m11 = json["correction"]["M"][0][0].get<double>();
  const std::string csv = render_export(report, ExportFormat::kCsv);
  const auto at = csv.find("\nM11,");
  ASSERT_NE(at, std::string::npos) << csv;
  EXPECT_EQ(std::stod(csv.substr(at + 5)), m11);
  EXPECT_NE(render_export(report, ExportFormat::kCHeader).find("rig_calibration_apply"),
            std::string::npos);
  for (const ExportFormat f : {ExportFormat::kJson, ExportFormat::kCsv, ExportFormat::kCHeader})
    EXPECT_EQ(export_format_from_string(to_string(f)), f);
  EXPECT_FALSE(export_format_from_string("xml"));
}

}  // namespace
}  // namespace rig::app::testing
