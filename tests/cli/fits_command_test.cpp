// Managed fits from the command line (issue 12): a bad fit cannot be exported by accident, the
// accepted fit is what goes out, and a dry run stores nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(RigCommand, ABadFitIsStoredRejectedAndCannotBeExportedByAccident) {
  import_paper();
  // The case: the attitude model through the wrong chain, worse after than before.
  const ProcessResult bad =
      rig({"fit", "1", "--model", "attitude", "--lab-field-from", "1", "--chain", "+z,+x,+y"});
  ASSERT_EQ(bad.status, 0) << bad.err;
  EXPECT_TRUE(contains(bad.out, "Verdict: REJECTED")) << bad.out;
  EXPECT_TRUE(contains(bad.out, "is worse than before")) << bad.out;
  EXPECT_TRUE(contains(bad.err, "stored REJECTED")) << bad.err;

  const ProcessResult refused = rig({"export", "1", "--format", "c-header", "--fit", "1"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_TRUE(contains(refused.err, "fit 1 of session 1 failed its quality gates")) << refused.err;
  EXPECT_TRUE(refused.out.empty()) << refused.out;
  const ProcessResult review = rig({"export", "1", "--format", "json"});
  EXPECT_EQ(review.status, 2);
  EXPECT_TRUE(contains(review.err, "fit 1 of session 1 was rejected")) << review.err;
  EXPECT_EQ(rig({"export", "1", "--format", "json", "--force"}).status, 0);
  EXPECT_EQ(rig({"accept", "1", "--fit", "1"}).status, 2);

  const json fits = rig_json({"fits", "1"});
  ASSERT_EQ(fits["fits"].size(), 1u);
  EXPECT_EQ(fits["fits"][0]["status"], "rejected");
  EXPECT_FALSE(fits["fits"][0]["reasons"].empty());
}

TEST_F(RigCommand, TheAcceptedFitIsWhatExportTakes) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);                     // fit 1: affine, l2
  ASSERT_EQ(rig({"fit", "1", "--loss", "huber"}).status, 0);  // fit 2: the latest
  const ProcessResult latest = rig({"export", "1", "--format", "json"});
  ASSERT_EQ(latest.status, 0) << latest.err;
  EXPECT_TRUE(contains(latest.err, "warning: session 1 has no accepted fit")) << latest.err;
  EXPECT_EQ(json::parse(latest.out)["fit"]["id"], 2);

  const json accepted = rig_json({"accept", "1", "--fit", "1", "--by", "ana"});
  EXPECT_EQ(accepted["accepted_by"], "ana");
  const ProcessResult out = rig({"export", "1", "--format", "json"});
  ASSERT_EQ(out.status, 0) << out.err;
  EXPECT_TRUE(out.err.empty()) << out.err;
  EXPECT_EQ(json::parse(out.out)["fit"]["id"], 1);

  const ProcessResult listed = rig({"fits", "1"});
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_TRUE(contains(listed.out, "accepted by ana")) << listed.out;
  EXPECT_TRUE(contains(listed.out, "candidate")) << listed.out;
}

// Issue 23, tried as a new user would: a fit REJECTED by its gates, force-accepted, then the
// certificate and the firmware exports.
TEST_F(RigCommand, AForceAcceptedRejectedFitLeavesOnlyWithForceAndMarked) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1", "--model", "attitude", "--lab-field-from", "1", "--chain", "+z,+x,+y"})
                .status,
            0);
  const ProcessResult no_accepted = rig({"certificate", "1"});
  EXPECT_EQ(no_accepted.status, 2);
  EXPECT_TRUE(contains(no_accepted.err, "session 1 has no accepted fit")) << no_accepted.err;
  // Forced only with a reason (issue 26).
  const ProcessResult no_reason = rig({"accept", "1", "--fit", "1", "--force", "--by", "ana"});
  EXPECT_EQ(no_reason.status, 2);
  EXPECT_TRUE(contains(no_reason.err, "--reason: say why fit 1 of session 1 is accepted"))
      << no_reason.err;
  const ProcessResult accepted = rig({"accept", "1", "--fit", "1", "--force", "--by", "ana",
                                      "--reason", "the lab field was off; see note 7"});
  ASSERT_EQ(accepted.status, 0) << accepted.err;

  EXPECT_TRUE(contains(accepted.err, "quality gates overridden")) << accepted.err;

  const ProcessResult refused = rig({"certificate", "1"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_TRUE(contains(refused.err, "fit 1 of session 1 failed its quality gates")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "is worse than before")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "give --force")) << refused.err;
  EXPECT_TRUE(refused.out.empty());

  const std::string page = (dir_ / "certificate.html").string();
  const ProcessResult forced = rig({"certificate", "1", "--force", "-o", page});
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_TRUE(contains(forced.err, "stamped \"quality gates overridden\"")) << forced.err;
  const std::string html = read_text(page);
  const std::string heading = html.substr(0, html.find("</header>"));
  EXPECT_TRUE(contains(heading, "quality gates overridden")) << heading;
  EXPECT_TRUE(contains(heading, "overridden by ana at ")) << heading;
  EXPECT_TRUE(contains(heading, "is worse than before")) << heading;

  for (const char* format : {"ardupilot", "px4", "c-header", "csv"}) {
    const ProcessResult out = rig({"export", "1", "--format", format});
    EXPECT_EQ(out.status, 2) << format;
    EXPECT_TRUE(contains(out.err, "failed its quality gates")) << format << ": " << out.err;
    EXPECT_EQ(rig({"export", "1", "--format", format, "--force"}).status, 0) << format;
  }
  const ProcessResult report = rig({"report", "1"});
  ASSERT_EQ(report.status, 0) << report.err;
  EXPECT_TRUE(contains(report.out, "Verdict: ACCEPTED WITH ITS QUALITY GATES OVERRIDDEN by ana"))
      << report.out;
  EXPECT_EQ(rig_json({"report", "1"})["standing"], "accepted, quality gates overridden");
}

// Without an accepted fit the firmware formats refuse, saying what to do; --fit N --force
// exports that fit. After rig accept of an older fit, report and sessions show it, with the
// newer candidate beside it.
TEST_F(RigCommand, TheAcceptedFitIsTheDefaultEverywhereAndANewerCandidateIsShownBesideIt) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);                     // fit 1
  ASSERT_EQ(rig({"fit", "1", "--loss", "huber"}).status, 0);  // fit 2, the latest
  for (const char* format : {"ardupilot", "px4", "c-header", "csv"}) {
    const ProcessResult refused = rig({"export", "1", "--format", format});
    EXPECT_EQ(refused.status, 2) << format;
    EXPECT_TRUE(contains(refused.err, "session 1 has no accepted fit: accept one")) << refused.err;
    EXPECT_TRUE(contains(refused.err, "--fit N --force")) << refused.err;
    EXPECT_TRUE(refused.out.empty()) << refused.out;
    const ProcessResult forced = rig({"export", "1", "--format", format, "--fit", "2", "--force"});
    EXPECT_EQ(forced.status, 0) << format << ": " << forced.err;
    EXPECT_FALSE(forced.out.empty());
  }
  EXPECT_EQ(rig({"export", "1", "--format", "px4", "--fit", "2"}).status, 2);  // not accepted
  EXPECT_EQ(rig_json({"report", "1"})["fit"], 2);  // no accepted fit: the latest

  ASSERT_EQ(rig({"accept", "1", "--fit", "1", "--by", "ana"}).status, 0);
  const json report = rig_json({"report", "1"});
  EXPECT_EQ(report["fit"], 1);
  EXPECT_EQ(report["standing"], "accepted");
  EXPECT_EQ(report["newer_candidate"]["id"], 2);
  const ProcessResult text = rig({"report", "1"});
  EXPECT_TRUE(contains(text.out, "Verdict: ACCEPTED by ana")) << text.out;
  EXPECT_TRUE(contains(text.out, "Newer candidate: fit 2 affine, after RMS ")) << text.out;

  const json sessions = rig_json({"sessions"});
  EXPECT_EQ(sessions["sessions"][0]["fit"]["id"], 1);
  EXPECT_EQ(sessions["sessions"][0]["fit"]["standing"], "accepted");
  EXPECT_EQ(sessions["sessions"][0]["newer_candidate"]["id"], 2);
  const ProcessResult table = rig({"sessions"});
  EXPECT_TRUE(contains(table.out, "1 affine accepted")) << table.out;
  EXPECT_TRUE(contains(table.out, "2 candidate")) << table.out;
  const ProcessResult shown = rig({"show", "1"});
  EXPECT_TRUE(contains(shown.out, "fit       fit 1 affine")) << shown.out;
  EXPECT_TRUE(contains(shown.out, "newer candidate: fit 2 affine")) << shown.out;
}

TEST_F(RigCommand, ADryRunPrintsTheFitAndStoresNothing) {
  import_paper();
  const json preview = rig_json({"fit", "1", "--dry-run"});
  EXPECT_TRUE(preview["fit"].is_null());
  EXPECT_NEAR(preview["result"]["fit_set"]["after"]["rms"].get<double>(), 155.9, 0.1);
  EXPECT_TRUE(rig_json({"fits", "1"})["fits"].empty());
  EXPECT_EQ(rig({"export", "1", "--format", "json"}).status, 2);  // there is nothing to export
}

TEST_F(RigCommand, ReportWritesOneSelfContainedHtmlPage) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const std::string page = (dir_ / "report.html").string();
  const ProcessResult r = rig({"report", "1", "--format", "html", "-o", page});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_text(page);
  for (const char* part : {"<!DOCTYPE html>", "id=\"verdict\"", "id=\"coverage\"", "<svg"})
    EXPECT_TRUE(contains(html, part)) << part;
  EXPECT_FALSE(contains(html, "<script")) << "the page runs nothing";
  EXPECT_FALSE(contains(html, "http://")) << "the page loads nothing";
  EXPECT_EQ(rig({"report", "1", "-o", page}).status, 2);  // -o is for the html page
}

// --offset and --limit page the HTML report's reading table as they page the text one.
TEST_F(RigCommand, ReportPagesTheHtmlReadingTable) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const std::string page = (dir_ / "report.html").string();
  const ProcessResult r =
      rig({"report", "1", "--format", "html", "-o", page, "--offset", "2", "--limit", "3"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_text(page);
  EXPECT_TRUE(contains(html, "Readings 3 to 5 of 8")) << html;
  EXPECT_TRUE(contains(html, "--offset 5 --limit 3"));
  ASSERT_EQ(rig({"report", "1", "--format", "html", "-o", page}).status, 0);
  EXPECT_FALSE(contains(read_text(page), "Readings 1 to")) << "8 readings: one table of all";
}

}  // namespace
}  // namespace rig::testing
