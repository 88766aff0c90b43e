#include "rig/app/review/report_html.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/fit/fit_request.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

const std::string kScript = "<script>alert(1)</script>";
const std::string kImg = "\"><img src=x onerror=alert(1)>";

class ReportHtml : public ::testing::Test {
 protected:
  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  drivers::RigProfile profile_ = load_rig_profile({});

  Report fit(int64_t session) {
    return fit_and_store(store_, session, fit_request({}, store_.session(session)));
  }

  // A run of the paper's 8 attitudes, as the engine stores it, with hostile text wherever a
  // user can write some: sensor, operator, notes, two labels, the procedure text.
  int64_t hostile_run() {
    db::NewSession run;
    run.source = "run";
    run.sensor = kScript;
    run.operator_name = kImg;
    run.notes = "notes " + kScript;
    run.rig_profile = profile_.text;
    run.procedure = rig::testing::read_text(std::string(RIG_PROCEDURES_DIR) + "/paper.toml") +
                    "\n# </pre>" + kScript + "\n";
    run.tool_version = "0.1.0";
    const int64_t id = store_.create_session(run);
    const auto pairs = db::parse_reading_csv(kData + "/paper-table1.csv").pairs;
    int index = 0;
    for (const std::string phase : {"reference", "carrier"})
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        db::Step s;
        s.phase = phase;
        s.index = index++;
        s.label = i == 0 ? kScript : i == 1 ? kImg : pairs[i].label;
        s.commanded = pairs[i].attitude;
        s.mean_nT = phase == "reference" ? *pairs[i].reference_nT : pairs[i].measured_nT;
        s.status = db::StepStatus::kCompleted;
        store_.add_step(id, s);
      }
    store_.add_event(id, "phase", kImg);
    return id;
  }
};

TEST_F(ReportHtml, HasEverySectionInOrderWithItsFigures) {
  const Report report = fit(import_paper(store_));
  const std::string html = render_report_html(report, store_, std::nullopt, "9.9.9");
  std::size_t previous = 0;
  for (const auto id : kReportHtmlSections) {
    const auto at = html.find("<section id=\"" + std::string(id) + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, previous) << id;
    previous = at;
  }
  // 8 fit readings: before, after and left-out bars (each series also has a legend swatch).
  const std::string errors = section(html, "errors");
  EXPECT_EQ(count(errors, "<svg"), 2) << "no test set: before/after, and after alone";
  EXPECT_EQ(count(errors, "<rect class=\"before\""), 9);
  EXPECT_EQ(count(errors, "<rect class=\"after\""), 2 * 9);
  EXPECT_EQ(count(errors, "<rect class=\"cv\""), 2 * 9);
  EXPECT_NE(errors.find("<title>before, t1: "), std::string::npos) << errors;
  EXPECT_EQ(count(section(html, "residuals"), "class=\"axis-x mark\""), 8);
  EXPECT_EQ(count(section(html, "coverage"), "class=\"set-fit mark\""), 8);
  EXPECT_NE(section(html, "coverage").find("Lambert azimuthal equal-area"), std::string::npos);
  // An import has no step times: no timeline figure, but the steps are listed.
  const std::string timeline = section(html, "timeline");
  EXPECT_EQ(count(timeline, "<svg"), 0);
  EXPECT_NE(timeline.find("16 steps, 0 retries, 0 stored unstable"), std::string::npos);
  const std::string verdict = section(html, "verdict");
  EXPECT_NE(verdict.find("class=\"status status-candidate\">candidate<"), std::string::npos);
  EXPECT_NE(verdict.find("<td class=\"num\">155.9</td>"), std::string::npos) << verdict;
  const std::string parameters = section(html, "parameters");
  EXPECT_NE(parameters.find(">A11<"), std::string::npos);
  EXPECT_NE(parameters.find("Decomposition A = K C"), std::string::npos);
  const std::string provenance = section(html, "provenance");
  EXPECT_NE(provenance.find("rig 9.9.9"), std::string::npos);
  EXPECT_NE(provenance.find(report.session.source_sha256.value()), std::string::npos);
}

TEST_F(ReportHtml, LoadsNothingAndRunsNothing) {
  const std::string html = render_report_html(fit(import_paper(store_)), store_,
                                              ReportVerdict{"accepted", {"rms < 200 nT"}}, "1");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* outside : {"http:", "https:", "src=", "href=", "<link", "<script", "<img",
                              "url(", "@import", "<iframe", "<object"})
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  EXPECT_NE(html.find("Content-Security-Policy\" content=\"default-src 'none'"), std::string::npos);
  EXPECT_NE(html.find("@page { size: A4"), std::string::npos);
  EXPECT_NE(html.find("class=\"status status-accepted\">accepted<"), std::string::npos);
  EXPECT_NE(html.find("<li>rms &lt; 200 nT</li>"), std::string::npos);
}

TEST_F(ReportHtml, EscapesEveryTextAUserWrote) {
  const int64_t id = hostile_run();
  const Report report = fit(id);
  const std::string html =
      render_report_html(report, store_, ReportVerdict{kImg, {kScript, kImg}}, kScript);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  const std::string script = "&lt;script&gt;alert(1)&lt;/script&gt;";
  const std::string img = "&quot;&gt;&lt;img src=x onerror=alert(1)&gt;";
  EXPECT_GE(count(section(html, "errors"), script), 3);   // label, tooltip, per-reading row
  EXPECT_GE(count(section(html, "coverage"), img), 1);    // tooltip
  EXPECT_GE(count(section(html, "verdict"), script), 1);  // a reason
  const std::string provenance = section(html, "provenance");
  EXPECT_NE(provenance.find("<dd>" + script + "</dd>"), std::string::npos);  // sensor
  EXPECT_NE(provenance.find("<dd>" + img + "</dd>"), std::string::npos);     // operator
  EXPECT_NE(provenance.find("# &lt;/pre&gt;" + script), std::string::npos);  // procedure text
  EXPECT_NE(provenance.find("<dd>paper</dd>"), std::string::npos);           // its name
  EXPECT_NE(section(html, "timeline").find(img), std::string::npos);         // an event
  EXPECT_NE(html.find("<title>rig report: session"), std::string::npos);
}

TEST_F(ReportHtml, ShowsTheStoredVerdictUnlessGivenAnother) {
  const int64_t session = import_paper(store_);
  const Report candidate = fit(session);
  store_.accept_fit(session, candidate.fit.id, kImg);
  const Report accepted = load_report(store_, session);
  const std::string shown =
      section(render_report_html(accepted, store_, std::nullopt, "1"), "verdict");
  EXPECT_NE(shown.find(">accepted<"), std::string::npos) << shown;
  EXPECT_NE(shown.find("Standing: accepted by &quot;&gt;&lt;img"), std::string::npos) << shown;
  const std::string given =
      section(render_report_html(accepted, store_, ReportVerdict{"rejected", {"a reason"}}, "1"),
              "verdict");
  EXPECT_NE(given.find("class=\"status status-rejected\">rejected<"), std::string::npos);
  EXPECT_NE(given.find("<li>a reason</li>"), std::string::npos);
  EXPECT_EQ(given.find("Standing:"), std::string::npos);
}

TEST_F(ReportHtml, HashesTheStoredProfileText) {
  db::NewSession run;
  run.source = "run";
  run.rig_profile = "abc";
  Report report = fit(import_paper(store_));
  report.session = store_.session(store_.create_session(run));
  const std::string provenance =
      section(render_report_html(report, store_, std::nullopt, "1"), "provenance");
  // FIPS 180-2, appendix B.1: SHA-256("abc").
  EXPECT_NE(provenance.find("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"),
            std::string::npos);
  EXPECT_NE(provenance.find("does not parse"), std::string::npos);
}

// Steps with times, as the engine writes them: the step, then its unstable notes.
TEST_F(ReportHtml, DrawsTheTimelineWithRetriesAndUnstableSteps) {
  db::NewSession run;
  run.source = "run";
  const int64_t id = store_.create_session(run);
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(3)); };
  const auto add = [&](int index, const std::string& label, bool unstable, int notes) {
    db::Step s;
    s.phase = "carrier";
    s.index = index;
    s.label = label;
    s.mean_nT = solver::Vec3(1e4, 2e4, 3e4);
    s.status = db::StepStatus::kCompleted;
    s.unstable = unstable;
    s.started = db::utc_now_iso8601();
    pause();
    s.finished = db::utc_now_iso8601();
    pause();
    store_.add_step(id, s);
    for (int i = 0; i < notes; ++i) store_.add_event(id, "unstable", label + " attempt");
    store_.add_event(id, "step", "carrier " + label + " stored");
    pause();
  };
  add(0, "a", false, 0);
  add(1, "b", false, 1);  // one failed attempt, then good: 1 retry
  add(2, "c", true, 3);   // three failed attempts, kept unstable: 2 retries
  Report report = fit(import_paper(store_));
  report.session = store_.session(id);
  const std::string timeline =
      section(render_report_html(report, store_, std::nullopt, "1"), "timeline");
  EXPECT_NE(timeline.find("3 steps, 3 retries, 1 stored unstable"), std::string::npos) << timeline;
  EXPECT_EQ(count(timeline, "<svg"), 1);
  EXPECT_EQ(count(timeline, "<rect class=\"span-ok\""), 1);
  EXPECT_EQ(count(timeline, "<rect class=\"span-retried\""), 1);
  EXPECT_EQ(count(timeline, "<rect class=\"span-unstable\""), 1);
  EXPECT_EQ(count(timeline, "<circle class=\"event-unstable mark\""), 4);
  EXPECT_NE(timeline.find("carrier c: "), std::string::npos);
}

}  // namespace
}  // namespace rig::app::testing
