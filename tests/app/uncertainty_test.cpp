// Predicted beside achieved (issue 27, items 2 and the 2x flag): runs on the simulator over
// Modbus TCP, fitted and reported as `rig run` does. A clean run achieves the standard errors
// the profile's noise model predicts for its own attitudes; a fixed attitude offset (the
// attitude model) or a walking lab field (the paired model, no reference magnetometer) is an
// error the noise model does not have, and the report flags it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/export/certificate.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"
#include "rig/app/run/run.h"
#include "rig/drivers/simulator.h"
#include "sim_run.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

constexpr double kUncertaintySpeed = 50.0;

class PredictedBesideAchieved : public ::testing::Test {
 protected:
  // Runs the shipped procedure `name` on a simulator with `truth` and `drift`, fitted as the
  // run fits it; returns the session's report as `rig report` loads it.
  Report run(const std::string& name, const drivers::MagneticTruth& truth,
             const drivers::LabDriftOptions& drift = {}) {
    drivers::SimOptions options;
    options.profile = load_rig_profile({});
    options.truth = truth;
    options.speed = kUncertaintySpeed;
    options.seed = 27;
    options.drift = drift;
    const SimulatedRun run =
        run_on_simulator(store_, options, std::string(RIG_PROCEDURES_DIR) + "/" + name + ".toml");
    EXPECT_EQ(run.result.outcome.status, db::SessionStatus::kCompleted)
        << run.result.outcome.reason;
    EXPECT_TRUE(run.result.report && run.result.report->uncertainty);  // the run's own report
    return load_report(store_, run.session);
  }

  static const UncertaintyCheck& check_of(const Report& report) {
    EXPECT_TRUE(report.uncertainty);
    static const UncertaintyCheck none;
    return report.uncertainty ? *report.uncertainty : none;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
};

TEST_F(PredictedBesideAchieved, ACleanPairedRunAchievesThePredictionAndIsNotFlagged) {
  const Report report = run("sphere24", drivers::default_truth());
  const UncertaintyCheck& check = check_of(report);
  ASSERT_EQ(check.missing, "");
  ASSERT_EQ(check.parameters.size(), 12u);
  for (const UncertaintyRow& row : check.parameters) {
    // s of 42 degrees of freedom scatters by about 11 %: generous bounds, not a timing.
    EXPECT_GT(row.ratio, 0.6) << row.name;
    EXPECT_LT(row.ratio, 1.5) << row.name;
    EXPECT_EQ(row.unit, row.name.front() == 'b' ? "nT" : "ppm");
  }
  EXPECT_FALSE(check.unexplained);
  EXPECT_NE(check.basis.find("fit attitudes of the session, 10 samples a step"), std::string::npos)
      << check.basis;
  EXPECT_NE(check.basis.find("10 samples"), std::string::npos) << check.basis;
  ASSERT_TRUE(check.predicted_test_after_rms_nT && check.achieved_test_after_rms_nT);

  // Every renderer shows it: JSON, text, HTML.
  const nlohmann::json json = report_json(report);
  EXPECT_EQ(json["uncertainty"]["parameters"].size(), 12u);
  EXPECT_EQ(json["uncertainty"]["unexplained"], false);
  EXPECT_TRUE(json["uncertainty"]["flag"].is_null());
  const std::string html = render_report_html(report, store_, std::nullopt, "test");
  const std::string section = testing::section(html, "uncertainty");
  EXPECT_NE(section.find("Predicted beside achieved"), std::string::npos);
  EXPECT_EQ(count(section, "<tr>"), 13);  // the header and the 12 parameters
  EXPECT_EQ(section.find(std::string(kUnexplainedErrorText)), std::string::npos);

  // And the certificate of the accepted fit.
  store_.accept_fit(report.session.id, report.fit.id, "tester");
  const Certificate certificate = make_certificate(store_, report.session.id, "test");
  ASSERT_TRUE(certificate.uncertainty);
  EXPECT_EQ(certificate.uncertainty->parameters.size(), 12u);
  const std::string page = render_certificate_html(certificate);
  EXPECT_NE(page.find("id=\"uncertainty\""), std::string::npos);
  EXPECT_NE(page.find("predicted / achieved"), std::string::npos);
}

TEST_F(PredictedBesideAchieved, AFixedAttitudeOffsetIsFlaggedInTheAttitudeModel) {
  const UncertaintyCheck clean = check_of(run("attitude24", drivers::default_truth()));
  ASSERT_EQ(clean.missing, "");
  EXPECT_FALSE(clean.unexplained) << clean.worst_ratio;

  drivers::MagneticTruth offset = drivers::default_truth();
  offset.attitude_offset_deg = {0.2, -0.3, 0.25};  // the table reports the commanded angles
  const Report report = run("attitude24", offset);
  const UncertaintyCheck& check = check_of(report);
  ASSERT_EQ(check.missing, "");
  EXPECT_TRUE(check.unexplained);
  EXPECT_GT(check.worst_ratio, 2.0);
  const nlohmann::json json = report_json(report);
  EXPECT_EQ(json["uncertainty"]["flag"], std::string(kUnexplainedErrorText));
  const std::string html = render_report_html(report, store_, std::nullopt, "test");
  EXPECT_NE(testing::section(html, "uncertainty").find(std::string(kUnexplainedErrorText)),
            std::string::npos);
}

TEST_F(PredictedBesideAchieved, AWalkingLabFieldIsFlaggedInThePairedModel) {
  drivers::LabDriftOptions drift;
  drift.walk_nt_per_sqrt_min = 20.0;  // no reference magnetometer on the default profile
  const Report report = run("sphere24", drivers::default_truth(), drift);
  const UncertaintyCheck& check = check_of(report);
  ASSERT_EQ(check.missing, "");
  EXPECT_TRUE(check.unexplained) << check.worst_ratio;
}

TEST_F(PredictedBesideAchieved, AnImportSaysWhatItLacks) {
  const int64_t id = import_paper(store_);
  FitRequest request;
  request.options.model = solver::Model::kAffine;
  const Report report = fit_and_store(store_, id, request);
  ASSERT_TRUE(report.uncertainty);
  EXPECT_NE(report.uncertainty->missing.find("no rig profile"), std::string::npos);
  EXPECT_TRUE(report.uncertainty->parameters.empty());
  EXPECT_TRUE(report_json(report)["uncertainty"]["missing"].is_string());
}

}  // namespace
}  // namespace rig::app::testing
