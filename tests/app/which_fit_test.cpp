// Which fit is "the" fit (issue 23): the accepted one is what a report and a session's summary
// show, with a newer fit beside it; and one rule for every firmware format and the
// certificate: the accepted fit, or another (or one that failed its gates) only with --force.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "rig/app/export/certificate.h"
#include "rig/app/export/export_formats.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/sessions.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

constexpr ExportFormat kFirmware[] = {ExportFormat::kCsv, ExportFormat::kCHeader,
                                      ExportFormat::kArdupilot, ExportFormat::kPx4};

std::string refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(not refused)";
}

class WhichFit : public ::testing::Test {
 protected:
  int64_t fit(const FitChoices& choices = {}) {
    return fit_and_store(store_, session_, fit_request(choices, store_.session(session_))).fit.id;
  }
  int64_t rejected_fit() {
    FitRequest request = fit_request({}, store_.session(session_));
    request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT
    const Report report = fit_and_store(store_, session_, request);
    EXPECT_EQ(report.fit.status, db::FitStatus::kRejected);
    return report.fit.id;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  int64_t session_ = import_paper(store_);
};

TEST_F(WhichFit, TheAcceptedFitIsReportedAndSummarizedWithTheNewerCandidateBesideIt) {
  const int64_t older = fit();
  FitChoices huber;
  huber.loss = "huber";
  const int64_t newer = fit(huber);
  accept_fit(store_, session_, older, "ana", false);

  const Report report = load_report(store_, session_);
  EXPECT_EQ(report.fit.id, older);
  ASSERT_TRUE(report.newer_candidate);
  EXPECT_EQ(report.newer_candidate->id, newer);
  EXPECT_EQ(report.newer_candidate->standing, FitStanding::kCandidate);
  const nlohmann::json json = report_json(report);
  EXPECT_EQ(json["fit"], older);
  EXPECT_EQ(json["standing"], "accepted");
  EXPECT_EQ(json["newer_candidate"]["id"], newer);
  EXPECT_FALSE(load_report(store_, session_, newer).newer_candidate);  // asked for by id

  const SessionSummary summary = session_summary(store_, session_);
  ASSERT_TRUE(summary.fits.fit);
  EXPECT_EQ(summary.fits.fit->id, older);
  EXPECT_EQ(summary.fits.fit->standing, FitStanding::kAccepted);
  ASSERT_TRUE(summary.fits.newer_candidate);
  EXPECT_EQ(summary.fits.newer_candidate->id, newer);
  EXPECT_EQ(session_json(summary)["fit"]["id"], older);
  EXPECT_EQ(session_json(summary)["newer_candidate"]["id"], newer);
  EXPECT_EQ(list_sessions(store_)[0].fits.fit->id, older);
}

TEST_F(WhichFit, WithoutAnAcceptedFitTheLatestIsShownAsACandidate) {
  fit();
  const int64_t latest = fit();
  const SessionSummary summary = session_summary(store_, session_);
  ASSERT_TRUE(summary.fits.fit);
  EXPECT_EQ(summary.fits.fit->id, latest);
  EXPECT_EQ(summary.fits.fit->standing, FitStanding::kCandidate);
  EXPECT_FALSE(summary.fits.newer_candidate);
  EXPECT_EQ(load_report(store_, session_).fit.id, latest);
  EXPECT_EQ(report_json(load_report(store_, session_))["standing"], "candidate");
}

TEST_F(WhichFit, FirmwareFormatsRefuseASessionWithoutAnAcceptedFitAndTakeFitNWithForce) {
  const int64_t id = fit();
  for (const ExportFormat format : kFirmware) {
    const std::string why =
        refusal([&] { choose_export_fit(store_, session_, std::nullopt, false, format); });
    EXPECT_NE(why.find("session 1 has no accepted fit"), std::string::npos) << why;
    EXPECT_NE(why.find("rig accept 1 --fit N"), std::string::npos) << why;
    EXPECT_NE(why.find("--fit N --force"), std::string::npos) << why;
    const std::string not_accepted =
        refusal([&] { choose_export_fit(store_, session_, id, false, format); });
    EXPECT_NE(not_accepted.find("is not the session's accepted fit"), std::string::npos)
        << not_accepted;
    EXPECT_EQ(choose_export_fit(store_, session_, id, true, format).report.fit.id, id);
  }
  // The review format stays as it was: the latest, with a warning.
  const ExportChoice json =
      choose_export_fit(store_, session_, std::nullopt, false, ExportFormat::kJson);
  EXPECT_EQ(json.report.fit.id, id);
  EXPECT_TRUE(json.warning);
  // The certificate, by the same rule.
  EXPECT_NE(refusal([&] { make_certificate(store_, session_, "t"); }).find("has no accepted fit"),
            std::string::npos);
  const Certificate forced = make_certificate(store_, session_, "t", {id, true});
  EXPECT_EQ(forced.fit_id, id);
  EXPECT_TRUE(forced.not_accepted_issued_by);
  EXPECT_FALSE(forced.gates_overridden);
}

// A fit the gates rejected is accepted only with force and a reason (issue 26, rig accept
// --force --reason and the review page alike); the reason is kept in an event with who and the
// gates' reasons. A blank reason is no reason. Once another fit is accepted over it, it is
// still rejected: accepting it again takes force and a reason again.
TEST_F(WhichFit, ARejectedFitIsAcceptedOnlyWithForceAndAReasonThatIsKept) {
  const int64_t id = rejected_fit();
  EXPECT_NE(refusal([&] { accept_fit(store_, session_, id, "ana", false); }).find("--force"),
            std::string::npos);
  for (const char* blank : {"", "  \n"})
    EXPECT_NE(refusal([&] {
                accept_fit(store_, session_, id, "ana", true, blank);
              }).find("--reason: say why fit " + std::to_string(id)),
              std::string::npos);
  EXPECT_FALSE(store_.accepted_fit(session_, db::FitReadings::kWithout));
  accept_fit(store_, session_, id, "ana", true, "the gate is too tight for this carrier");
  EXPECT_EQ(store_.accepted_fit(session_, db::FitReadings::kWithout)->id, id);
  const auto events = store_.events(session_);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, "fit-accepted");
  EXPECT_NE(events.back().message.find("accepted by ana over its failed quality gates"),
            std::string::npos)
      << events.back().message;
  EXPECT_NE(events.back().message.find("because: the gate is too tight for this carrier"),
            std::string::npos);
  accept_fit(store_, session_, fit(), "bo", false);  // a good fit: no reason needed
  EXPECT_NE(refusal([&] { accept_fit(store_, session_, id, "ana", true); }).find("--reason"),
            std::string::npos);
}

TEST_F(WhichFit, AFitThatFailedItsGatesGoesOutOnlyWithForceEvenWhenAccepted) {
  const int64_t id = rejected_fit();
  accept_fit(store_, session_, id, "ana", true, "released for a test");
  for (const ExportFormat format : kFirmware) {
    const std::string why =
        refusal([&] { choose_export_fit(store_, session_, std::nullopt, false, format); });
    EXPECT_NE(why.find("failed its quality gates"), std::string::npos) << why;
    EXPECT_NE(why.find("overridden by ana"), std::string::npos) << why;
    EXPECT_NE(why.find("--force"), std::string::npos) << why;
    EXPECT_EQ(choose_export_fit(store_, session_, std::nullopt, true, format).report.fit.id, id);
  }
  // Another fit accepted over it puts it back to candidate in the store: still rejected here.
  const int64_t good = fit();
  accept_fit(store_, session_, good, "bo", false);
  EXPECT_EQ(fit_standing(store_.fit(session_, id)), FitStanding::kRejected);
  EXPECT_NE(refusal([&] {
              choose_release_fit(store_, session_, id, false);
            }).find("failed its quality gates"),
            std::string::npos);
  EXPECT_NE(refusal([&] {
              choose_export_fit(store_, session_, id, false, ExportFormat::kJson);
            }).find("was rejected"),
            std::string::npos);
}

}  // namespace
}  // namespace rig::app::testing
