// What a fit did about the drift, stored with it (issue 28, items 4 and 5): the correction's
// name and figures, and the same fit without the correction, read back from the store by the
// report, the exports and the certificate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "drift_run.h"
#include "rig/app/export/certificate.h"
#include "rig/app/export/export_formats.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/review/drift_report.h"
#include "rig/app/review/report_html.h"
#include "rig/db/fit_json.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

// One drifting paired run for every test here: a strong walk, so that the correction matters.
class DriftRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    store_ = new db::Store(open_store(*dir_ / "rig.db", StoreAccess::kCreate));
    drivers::LabDriftOptions drift;
    drift.walk_nt_per_sqrt_min = 20.0;
    session_ = run_with_reference(*store_, "paper", drift);
  }
  static void TearDownTestSuite() {
    delete store_;
    delete dir_;
  }

  static Report fit(DriftChoice drift) {
    FitRequest request;
    request.drift = drift;
    return fit_and_store(*store_, session_, request);
  }
  static solver::FitResult stored(const Report& report) {
    return store_->fit(session_, report.fit.id).result;
  }

  static TempDir* dir_;
  static db::Store* store_;
  static int64_t session_;
};
TempDir* DriftRecord::dir_ = nullptr;
db::Store* DriftRecord::store_ = nullptr;
int64_t DriftRecord::session_ = 0;

TEST_F(DriftRecord, ACorrectedFitStoresTheCorrectionAndTheFitWithoutIt) {
  const solver::FitResult r = stored(fit(DriftChoice::kDefault));
  ASSERT_TRUE(r.drift);
  EXPECT_EQ(r.drift->correction, "reference");
  EXPECT_TRUE(r.drift->reference_logged);
  EXPECT_GT(r.drift->moved_nT, 5.0);
  ASSERT_TRUE(r.drift->reference_noise_nT && r.drift->correction_sigma_nT);
  // On this walk the smoother may put all of the track's variance in the walk (noise 0); what
  // remains in a corrected reading is the walk's estimate between samples, never 0.
  EXPECT_GE(*r.drift->reference_noise_nT, 0.0);
  EXPECT_GT(*r.drift->correction_sigma_nT, 0.0);
  EXPECT_EQ(r.drift->without_reference, 0);
  // The same as `rig fit --drift none` makes, to the bit.
  const solver::FitResult none = stored(fit(DriftChoice::kNone));
  ASSERT_TRUE(r.drift->uncorrected_fit_set && r.drift->uncorrected_test_set && none.test_set);
  EXPECT_EQ(r.drift->uncorrected_fit_set->after.rms, none.fit_set.after.rms);
  EXPECT_EQ(r.drift->uncorrected_test_set->after.rms, none.test_set->after.rms);
  EXPECT_GT(r.drift->uncorrected_test_set->after.rms, r.test_set->after.rms);
}

TEST_F(DriftRecord, AnUncorrectedFitStoresThatNoneWasApplied) {
  const solver::FitResult r = stored(fit(DriftChoice::kNone));
  ASSERT_TRUE(r.drift);
  EXPECT_EQ(r.drift->correction, "none");
  EXPECT_TRUE(r.drift->reference_logged);
  EXPECT_GT(r.drift->moved_nT, 5.0);
  EXPECT_FALSE(r.drift->correction_sigma_nT);
  EXPECT_FALSE(r.drift->uncorrected_fit_set);
}

// A fit stored before the record (no "drift" key) reads without one; a record reads back whole.
TEST_F(DriftRecord, TheRecordRoundTripsAndAnOlderFitReadsWithout) {
  const solver::FitResult r = stored(fit(DriftChoice::kDefault));
  nlohmann::json j = db::to_json(r, false);
  const solver::FitResult again = db::fit_result_from_json(j);
  ASSERT_TRUE(again.drift);
  EXPECT_EQ(db::to_json(again, false).dump(), j.dump());
  j.erase("drift");
  EXPECT_FALSE(db::fit_result_from_json(j).drift);
}

}  // namespace
}  // namespace rig::app::testing

namespace rig::app::testing {
namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string drift_section(const std::string& html) {
  const auto at = html.find("<section id=\"drift\">");
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</section>", at) - at);
}

// The HTML report (and so the session page, which draws the same sections) says which
// correction was applied, with the table with and without it and the timeline.
TEST_F(DriftRecord, TheHtmlReportShowsTheCorrectionTheComparisonAndTheTimeline) {
  const Report corrected = fit(DriftChoice::kDefault);
  const std::string section = drift_section(render_report_html(
      load_report(*store_, session_, corrected.fit.id), *store_, std::nullopt, "test"));
  ASSERT_FALSE(section.empty());
  EXPECT_TRUE(has(section, "drift correction: reference"));
  EXPECT_TRUE(has(section, "with the correction (reference)"));
  EXPECT_TRUE(has(section, "without (refit, --drift none)"));
  EXPECT_TRUE(has(section, "line-chart")) << section;
  EXPECT_TRUE(has(section, "band-step"));
  EXPECT_FALSE(has(section, "Warning:"));
}

// Uncorrected, the warning that the field moved more than the noise is in the text the HTML
// and the JSON report carry.
TEST_F(DriftRecord, TheWarningIsInTheHtmlAndTheJsonReport) {
  const Report none = fit(DriftChoice::kNone);
  const Report loaded = load_report(*store_, session_, none.fit.id);
  const std::string section =
      drift_section(render_report_html(loaded, *store_, std::nullopt, "test"));
  EXPECT_TRUE(has(section, "drift correction: none, although a reference magnetometer was logged"));
  EXPECT_TRUE(has(section, "Warning: the field moved")) << section;
  const nlohmann::json j = report_json(loaded);
  EXPECT_EQ(j.at("result").at("drift").at("correction"), "none");
  bool warned = false;
  for (const auto& w : j.at("result").at("warnings"))
    warned = warned || has(w.get<std::string>(), "no correction was applied");
  EXPECT_TRUE(warned);
}

// 10^5 samples of a long run, a failed stretch in the middle and hundreds of steps: the
// timeline stays bounded and the gap is a break in the line.
TEST(DriftTimeline, IsBoundedAndShowsAGapAsAGap) {
  std::vector<db::ReferenceSample> samples;
  const int64_t t0 = 1'800'000'000'000'000;
  for (int64_t i = 0; i < 100'000; ++i) {
    db::ReferenceSample s{t0 + i * 100'000, solver::Vec3(0.001 * static_cast<double>(i), 0, 0)};
    if (i >= 50'000 && i < 50'100) s.field_nT.reset();  // 10 s of failed reads
    samples.push_back(s);
  }
  std::vector<std::pair<double, double>> steps;
  for (int k = 0; k < 900; ++k) steps.push_back({1.8e9 + 10.0 * k + 2.0, 1.8e9 + 10.0 * k + 8.0});
  const DriftTimeline t = drift_timeline(samples, steps, 1.0);
  EXPECT_EQ(t.samples, 99'900);
  EXPECT_EQ(t.failures, 100);
  EXPECT_EQ(t.gaps, 1);
  EXPECT_LE(t.t_s.size(), 2 * kDriftTimelinePoints + 2);
  EXPECT_LE(t.step_bands_s.size(), kDriftTimelinePoints);
  int breaks = 0;
  for (const double v : t.variation_nT[0]) breaks += std::isnan(v);
  EXPECT_EQ(breaks, 1);
  // The variation from the first point: the ramp's 100 nT over the run, less its first slice.
  EXPECT_NEAR(t.variation_nT[0].back(), 100.0 - 100.0 / kDriftTimelinePoints, 0.5);
  const std::string svg = drift_timeline_svg(t);
  EXPECT_LT(svg.size(), 200'000u);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), 'M'), 3 * 2 + 0) << "one move per stretch";
}

}  // namespace
}  // namespace rig::app::testing

namespace rig::app::testing {
namespace {

// Every export names the correction applied (issue 28, item 5): a corrected fit and an
// uncorrected fit of the same session give the two statements.
TEST_F(DriftRecord, EachExportNamesTheCorrectionApplied) {
  for (const auto& [choice, words] :
       {std::pair{DriftChoice::kDefault, std::string("drift correction: reference (")},
        std::pair{DriftChoice::kNone, std::string("drift correction: none, although")}}) {
    const Report report = load_report(*store_, session_, fit(choice).fit.id);
    const RawReadings raw = raw_readings(*store_, report);
    for (const ExportFormat format :
         {ExportFormat::kJson, ExportFormat::kCsv, ExportFormat::kCHeader, ExportFormat::kArdupilot,
          ExportFormat::kPx4}) {
      const std::string text = render_export(report, format, raw);
      EXPECT_NE(text.find(words), std::string::npos) << to_string(format) << ":\n" << text;
    }
    const nlohmann::json j = export_json(report, raw);
    EXPECT_EQ(j.at("fit").at("drift").at("correction"),
              choice == DriftChoice::kNone ? "none" : "reference");
  }
}

// The certificate states the correction, and its U of b grows by the reference's own noise,
// combined in quadrature: the same fit with the term taken out of its stored record gives the
// U without it.
TEST_F(DriftRecord, TheCertificatesUncertaintyIncludesTheReferencesNoise) {
  const int64_t id = fit(DriftChoice::kDefault).fit.id;
  const CertificateChoice choice{id, true};
  const Certificate with = make_certificate(*store_, session_, "test", choice);
  EXPECT_NE(with.drift.find("drift correction: reference ("), std::string::npos) << with.drift;
  const solver::FitResult stored = store_->fit(session_, id).result;
  ASSERT_TRUE(with.drift_U_nT);
  EXPECT_DOUBLE_EQ(*with.drift_U_nT, 2.0 * *stored.drift->correction_sigma_nT);
  store_->database().execute(
      "UPDATE fits SET result = json_set(result, '$.drift.correction_sigma_nT', json('null')) "
      "WHERE id = " +
      std::to_string(id));
  const Certificate without = make_certificate(*store_, session_, "test", choice);
  EXPECT_FALSE(without.drift_U_nT);
  ASSERT_EQ(with.correction.size(), without.correction.size());
  for (std::size_t k = 0; k < with.correction.size(); ++k) {
    const auto& a = with.correction[k];
    const auto& b = without.correction[k];
    if (a.unit == "nT")
      EXPECT_NEAR(a.expanded_uncertainty, std::hypot(b.expanded_uncertainty, *with.drift_U_nT),
                  1e-12)
          << a.name;
    else
      EXPECT_EQ(a.expanded_uncertainty, b.expanded_uncertainty) << a.name;
  }
  EXPECT_NE(render_certificate_html(with).find("Its term of the budget: U = "), std::string::npos);
}

}  // namespace
}  // namespace rig::app::testing
