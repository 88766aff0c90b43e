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
  const ProcessResult bad = rig({"fit", "1", "--model", "attitude", "--lab-field-from", "1",
                                 "--chain", "+z,+x,+y"});
  ASSERT_EQ(bad.status, 0) << bad.err;
  EXPECT_TRUE(contains(bad.out, "Verdict: REJECTED")) << bad.out;
  EXPECT_TRUE(contains(bad.out, "is worse than before")) << bad.out;
  EXPECT_TRUE(contains(bad.err, "stored REJECTED")) << bad.err;

  const ProcessResult refused = rig({"export", "1", "--format", "c-header"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_TRUE(contains(refused.err, "fit 1 of session 1 was rejected")) << refused.err;
  EXPECT_TRUE(refused.out.empty()) << refused.out;
  EXPECT_EQ(rig({"export", "1", "--format", "json", "--force"}).status, 0);
  EXPECT_EQ(rig({"accept", "1", "--fit", "1"}).status, 2);

  const json fits = rig_json({"fits", "1"});
  ASSERT_EQ(fits["fits"].size(), 1u);
  EXPECT_EQ(fits["fits"][0]["status"], "rejected");
  EXPECT_FALSE(fits["fits"][0]["reasons"].empty());
}

TEST_F(RigCommand, TheAcceptedFitIsWhatExportTakes) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);                      // fit 1: affine, l2
  ASSERT_EQ(rig({"fit", "1", "--loss", "huber"}).status, 0);   // fit 2: the latest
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

}  // namespace
}  // namespace rig::testing
