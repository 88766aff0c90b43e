// What a reviewer does from the session page (issue 26), each the same rig::app call as the
// command's: every export format as a download with the bytes `rig export` writes for the same
// fit and options (the real rig executable, byte for byte) and the name its --json gives; the
// HTML report; the certificate of the accepted fit only, with the command's refusal otherwise;
// and, with --allow-edit only, accept with a confirmation, a rejected fit only with a force
// and a reason.
#include <nlohmann/json.hpp>
#include <regex>

#include "review_test_util.h"
#include "rig/app/common/html.h"
#include "rig/app/export/export_request.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/report_html.h"

namespace rig::web {
namespace {

using testing::RunningServer;

class ReviewActions : public testing::ReviewedSession {
 protected:
  void SetUp() override { import_session(); }
  std::string csrf(RunningServer& server) {
    const auto res = server.client()->Get(path_);
    std::smatch m;
    const std::regex field(R"re(<input type="hidden" name="csrf" value="([0-9a-f]+)">)re");
    if (!res || !std::regex_search(res->body, m, field)) return {};
    return m[1];
  }
  httplib::Result accept(RunningServer& server, httplib::Params form) {
    form.emplace("csrf", csrf(server));
    form.emplace("uuid", store(app::StoreAccess::kRead).session(id_).uuid);
    return server.client()->Post(path_ + "/accept", {{"Origin", server.origin()}}, form);
  }
};

// Each format with its options, under the names of rig export's options: the download is the
// command's output, byte for byte, named as the command's --json says.
TEST_F(ReviewActions, EveryExportDownloadsAsTheCommandWritesIt) {
  accept_first_fit();
  RunningServer server(options());
  const std::vector<std::vector<std::pair<std::string, std::string>>> cases = {
      {{"format", "json"}},
      {{"format", "csv"}},
      {{"format", "csv"}, {"units", "uT"}},
      {{"format", "c-header"}},
      {{"format", "c-header"},
       {"symbol-prefix", "mag0_"},
       {"type", "float"},
       {"units", "LSB"},
       {"lsb-per-unit", "1090"}},
      {{"format", "ardupilot"}},
      {{"format", "ardupilot"}, {"instance", "2"}, {"orientation", "YAW_90"}},
      {{"format", "px4"}},
      {{"format", "px4"}, {"instance", "1"}, {"vehicle-id", "3"}}};
  for (const auto& options : cases) {
    std::vector<std::string> args = {"export", std::to_string(id_), "--fit", "1"};
    std::vector<std::pair<std::string, std::string>> query = {{"fit", "1"}};
    for (const auto& [name, value] : options) {
      args.insert(args.end(), {"--" + name, value});
      query.emplace_back(name, value);
    }
    std::string url = path_ + "/export?";
    for (const auto& [name, value] : query) url += name + "=" + value + "&";
    const std::string what = url;
    const auto res = server.client()->Get(url);
    ASSERT_TRUE(res) << what;
    ASSERT_EQ(res->status, 200) << what << ": " << res->body.substr(0, 300);
    const auto cli = rig(args);
    ASSERT_EQ(cli.status, 0) << what << ": " << cli.err;
    EXPECT_TRUE(res->body == cli.out) << what << ": the download differs from rig export";
    // --json with -o describes the file, its name among the rest.
    args.insert(args.begin(), "--json");
    args.insert(args.end(), {"-o", (dir_ / "export.out").string()});
    const auto described = rig(args);
    const std::string name =
        nlohmann::json::parse(described.out).value("file_name", std::string("(none)"));
    EXPECT_EQ(res->get_header_value("Content-Disposition"), "attachment; filename=\"" + name + "\"")
        << what;
  }
  EXPECT_EQ(app::export_file_name(store(app::StoreAccess::kRead).session(id_), 1,
                                  app::ExportFormat::kArdupilot),
            "MAG-0001-session-" + std::to_string(id_) + "-fit-1.param");
}

// The firmware formats take the accepted fit (choose_release_fit): without one, the page says
// what rig export says; with force, as rig export --force.
TEST_F(ReviewActions, AFirmwareDownloadWithoutAnAcceptedFitIsRefusedAsTheCommandRefusesIt) {
  RunningServer server(options());
  const auto res = server.client()->Get(path_ + "/export?fit=1&format=px4");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_EQ(res->get_header_value("Content-Disposition"), "");
  const auto cli = rig({"export", std::to_string(id_), "--fit", "1", "--format", "px4"});
  EXPECT_EQ(cli.status, 2);
  const std::string message = cli.err.substr(cli.err.find("fit 1 of session"));
  const std::string first_line = message.substr(0, message.find('\n'));
  EXPECT_NE(res->body.find(app::html_escape(first_line)), std::string::npos) << first_line << "\n"
                                                                             << res->body;
  const auto forced = server.client()->Get(path_ + "/export?fit=1&format=px4&force=yes");
  ASSERT_TRUE(forced);
  EXPECT_EQ(forced->status, 200);
  EXPECT_EQ(forced->body,
            rig({"export", std::to_string(id_), "--fit", "1", "--format", "px4", "--force"}).out);
  const auto bad = server.client()->Get(path_ + "/export?fit=1&format=text");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
}

TEST_F(ReviewActions, TheReportOpensAsTheCommandsPageAndTheCertificateOnlyForTheAcceptedFit) {
  RunningServer server(options());
  const auto report = server.client()->Get(path_ + "/report.html?fit=1");
  ASSERT_TRUE(report);
  ASSERT_EQ(report->status, 200);
  for (const auto section : app::kReportHtmlSections)
    EXPECT_NE(report->body.find("<section id=\"" + std::string(section) + "\""), std::string::npos)
        << section;
  EXPECT_EQ(report->get_header_value("Content-Security-Policy").find("script-src"),
            std::string::npos);
  const auto refused = server.client()->Get(path_ + "/certificate.html?fit=1");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  const auto cli = rig({"certificate", std::to_string(id_), "--fit", "1"});
  EXPECT_EQ(cli.status, 2);
  EXPECT_NE(cli.err.find("is not the session's accepted fit"), std::string::npos) << cli.err;
  EXPECT_NE(refused->body.find(app::html_escape("is not the session's accepted fit")),
            std::string::npos)
      << refused->body;
  accept_first_fit();
  const auto certificate = server.client()->Get(path_ + "/certificate.html?fit=1");
  ASSERT_TRUE(certificate);
  ASSERT_EQ(certificate->status, 200);
  EXPECT_NE(certificate->body.find("RIG-" + std::to_string(id_) + "-1"), std::string::npos);
}

// Read-only: downloads, report and certificate offered; accept neither offered nor routed.
TEST_F(ReviewActions, AReadOnlyServerOffersTheDownloadsAndTheReportButNoAccept) {
  RunningServer server(options(false));
  const auto page = server.client()->Get(path_);
  ASSERT_TRUE(page);
  for (const char* format : {"json", "csv", "c-header", "ardupilot", "px4"})
    EXPECT_NE(page->body.find("data-format=\"" + std::string(format) + "\""), std::string::npos)
        << format;
  EXPECT_NE(page->body.find("id=\"open-report\""), std::string::npos);
  EXPECT_NE(page->body.find("id=\"open-certificate\""), std::string::npos);
  EXPECT_EQ(page->body.find("id=\"accept-fit\""), std::string::npos);
  const auto confirm = server.client()->Get(path_ + "/accept?fit=1");
  ASSERT_TRUE(confirm);
  EXPECT_EQ(confirm->status, 404);
  const auto posted = accept(server, {{"fit", "1"}});
  ASSERT_TRUE(posted);
  EXPECT_EQ(posted->status, 404);
  EXPECT_FALSE(accepted());
}

// The confirmation shows the standing and the gates' reasons; a rejected fit needs the force
// and a reason, as rig accept does, and the reason is kept.
TEST_F(ReviewActions, AcceptConfirmsWithTheVerdictAndARejectedFitNeedsForceAndAReason) {
  const int64_t rejected = rejected_fit();
  RunningServer server(options(true));
  const auto page = server.client()->Get(path_ + "?fit=" + std::to_string(rejected));
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("href=\"" + path_ + "/accept?fit=" + std::to_string(rejected)),
            std::string::npos);
  const auto confirm = server.client()->Get(path_ + "/accept?fit=" + std::to_string(rejected));
  ASSERT_TRUE(confirm);
  ASSERT_EQ(confirm->status, 200);
  const db::FitRecord fit = store(app::StoreAccess::kRead).fit(id_, rejected);
  EXPECT_NE(confirm->body.find(app::html_escape(app::standing_text(fit))), std::string::npos)
      << confirm->body;
  EXPECT_NE(
      confirm->body.find("<ul id=\"accept-reasons\"><li>" + app::html_escape(fit.reasons.at(0))),
      std::string::npos);
  EXPECT_NE(confirm->body.find("name=\"reason\""), std::string::npos);

  const std::string fit_id = std::to_string(rejected);
  const auto no_force = accept(server, {{"fit", fit_id}});
  ASSERT_TRUE(no_force);
  EXPECT_EQ(no_force->status, 400);
  EXPECT_NE(no_force->body.find("was rejected"), std::string::npos) << no_force->body;
  const auto no_reason = accept(server, {{"fit", fit_id}, {"force", "yes"}, {"reason", " "}});
  ASSERT_TRUE(no_reason);
  EXPECT_EQ(no_reason->status, 400);
  EXPECT_NE(no_reason->body.find("--reason: say why"), std::string::npos) << no_reason->body;
  EXPECT_FALSE(accepted());
  const auto done = accept(
      server, {{"fit", fit_id}, {"force", "yes"}, {"reason", "carrier swapped"}, {"by", "ana"}});
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, 303) << done->body;
  EXPECT_EQ(done->get_header_value("Location"), path_ + "?fit=" + fit_id + "#review");
  EXPECT_EQ(accepted(), rejected);
  const db::FitRecord now = store(app::StoreAccess::kRead).fit(id_, rejected);
  EXPECT_EQ(now.accepted_by, "ana");
  EXPECT_NE(
      store(app::StoreAccess::kRead).events(id_).back().message.find("because: carrier swapped"),
      std::string::npos);
  // A fit that passed its gates: no force asked; by default the client's address.
  const auto plain = accept(server, {{"fit", "1"}});
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->status, 303) << plain->body;
  EXPECT_EQ(accepted(), 1);
  EXPECT_EQ(store(app::StoreAccess::kRead).fit(id_, 1).accepted_by, "rig serve client 127.0.0.1");
  // Checked as every write is: another origin changes nothing.
  const auto foreign = server.client()->Post(
      path_ + "/accept", {{"Origin", "http://evil.example"}},
      httplib::Params{{"fit", fit_id}, {"csrf", csrf(server)}, {"force", "yes"}, {"reason", "x"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  EXPECT_EQ(accepted(), 1);
}

}  // namespace
}  // namespace rig::web
