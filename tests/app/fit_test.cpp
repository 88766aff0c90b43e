#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/export/export_formats.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/fit/fits.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

class AppFit : public ::testing::Test {
 protected:
  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  int64_t session_ = import_paper(store_);
};

TEST_F(AppFit, FitsStoresAndReturnsTheReportOfTheStoredFit) {
  const FitRequest request = fit_request({}, store_.session(session_));
  const Report report = fit_and_store(store_, session_, request);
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
  const Report report = fit_and_store(store_, session_, fit_request({}, store_.session(session_)));
  const nlohmann::json json = nlohmann::json::parse(
      render_export(report, ExportFormat::kJson, raw_readings(store_, report)));
  EXPECT_EQ(json["format"], "rig-calibration");
  const double m11 = json["correction"]["M"][0][0].get<double>();
  const std::string csv = render_export(report, ExportFormat::kCsv, raw_readings(store_, report));
  const auto at = csv.find("\nM11,");
  ASSERT_NE(at, std::string::npos) << csv;
  EXPECT_EQ(std::stod(csv.substr(at + 5)), m11);
  EXPECT_NE(render_export(report, ExportFormat::kCHeader, raw_readings(store_, report))
                .find("rig_calibration_apply"),
            std::string::npos);
  for (const ExportFormat f : {ExportFormat::kJson, ExportFormat::kCsv, ExportFormat::kCHeader})
    EXPECT_EQ(export_format_from_string(to_string(f)), f);
  EXPECT_FALSE(export_format_from_string("xml"));
}

TEST_F(AppFit, AGoodFitIsACandidateAndExportWarnsUntilOneIsAccepted) {
  const Report first = fit_and_store(store_, session_, fit_request({}, store_.session(session_)));
  EXPECT_EQ(first.fit.status, db::FitStatus::kCandidate);
  EXPECT_TRUE(first.fit.reasons.empty());
  FitChoices huber;
  huber.loss = "huber";
  const Report second =
      fit_and_store(store_, session_, fit_request(huber, store_.session(session_)));
  const ExportChoice latest =
      choose_export_fit(store_, session_, std::nullopt, false, ExportFormat::kJson);
  EXPECT_EQ(latest.report.fit.id, second.fit.id);
  ASSERT_TRUE(latest.warning);
  EXPECT_NE(latest.warning->find("no accepted fit"), std::string::npos) << *latest.warning;

  accept_fit(store_, session_, first.fit.id, "ana", false);
  const ExportChoice accepted =
      choose_export_fit(store_, session_, std::nullopt, false, ExportFormat::kJson);
  EXPECT_EQ(accepted.report.fit.id, first.fit.id);  // the accepted one, not the latest
  EXPECT_FALSE(accepted.warning);
  EXPECT_EQ(accepted.report.fit.accepted_by.value_or(""), "ana");
  const nlohmann::json listed = fits_json(store_.fits(session_));
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0]["status"], "accepted");
  EXPECT_EQ(listed[1]["status"], "candidate");
  EXPECT_EQ(listed[0]["n_fit"], 8);
}

TEST_F(AppFit, AFitWorseAfterThanBeforeIsStoredRejectedAndExportRefusesIt) {
  // The acceptance limit below the fit's own RMS, and the gate "worse than before" seen alone
  // on a made-up result.
  FitRequest request = fit_request({}, store_.session(session_));
  request.acceptance.max_after_rms_nT = 10.0;
  const Report rejected = fit_and_store(store_, session_, request);
  EXPECT_EQ(rejected.fit.status, db::FitStatus::kRejected);
  ASSERT_GE(rejected.fit.reasons.size(), 1u);  // the fit set, and cross-validated too
  EXPECT_NE(rejected.fit.reasons[0].find("on the fit set 155.9 nT is above the procedure's "
                                         "max_after_rms_nT 10.0 nT"),
            std::string::npos)
      << rejected.fit.reasons[0];
  try {
    choose_export_fit(store_, session_, std::nullopt, false, ExportFormat::kJson);
    FAIL() << "a rejected fit was chosen for export";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("was rejected"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(choose_export_fit(store_, session_, std::nullopt, true, ExportFormat::kJson));
  EXPECT_THROW(accept_fit(store_, session_, rejected.fit.id, "ana", false), std::invalid_argument);

  solver::FitResult worse;
  worse.fit_set.before = {8, -1, 1, 0, 1678.2, 3000};
  worse.fit_set.after = {8, -1, 1, 0, 4585.0, 9000};
  const db::FitVerdict verdict = judge_fit(worse, {});
  EXPECT_EQ(verdict.status, db::FitStatus::kRejected);
  ASSERT_EQ(verdict.reasons.size(), 1u);
  EXPECT_EQ(verdict.reasons[0],
            "after RMS on the fit set 4585.0 nT is worse than before (1678.2 nT)");
}

TEST_F(AppFit, ADryRunReportsTheFitAndStoresNothing) {
  const Report preview = fit_preview(store_, session_, fit_request({}, store_.session(session_)));
  EXPECT_EQ(preview.fit.id, 0);
  EXPECT_NEAR(preview.fit.result.fit_set.after.rms, 155.9, 0.1);
  EXPECT_TRUE(report_json(preview)["fit"].is_null());
  EXPECT_TRUE(store_.fits(session_).empty());
}

TEST_F(AppFit, AnImportBorrowsNoLabFieldAndNoChainFromTheShippedProfile) {
  FitChoices attitude;
  attitude.model = "attitude";
  try {
    fit_and_store(store_, session_, fit_request(attitude, store_.session(session_)));
    FAIL() << "the attitude model took the shipped profile's lab field for an import";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("was imported"), std::string::npos) << e.what();
  }
  attitude.lab_field = "30000,0,40000";
  EXPECT_THROW(fit_and_store(store_, session_, fit_request(attitude, store_.session(session_))),
               std::invalid_argument);  // still no chain
  attitude.chain = "+z,+x,+y";
  const Report report =
      fit_and_store(store_, session_, fit_request(attitude, store_.session(session_)));
  EXPECT_EQ(report.fit.result.model, solver::Model::kAttitude);
  ASSERT_TRUE(report.fit.result.sphere_coverage);  // for every model now, for min_coverage
  EXPECT_EQ(store_.fits(session_).size(), 1u);
}

}  // namespace
}  // namespace rig::app::testing
