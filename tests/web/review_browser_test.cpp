// The reviewer's actions clicked in chromium (issue 26), over WebDriver (webdriver.h), against
// a server in the test: accept through the confirmation (a rejected fit only with the force
// box and a reason), every export downloaded by its link and equal byte for byte to what
// `rig export` writes, the report and the certificate opened, and a read-only server without
// accept.
//
// RIG_SERVE_SCREENSHOTS=DIR keeps the screenshots there (docs/serve-review.png,
// docs/serve-accept.png).
#include <cstdlib>

#include "png_pixels.h"
#include "review_test_util.h"
#include "rig/app/common/html.h"
#include "rig/app/export/export_request.h"
#include "rig/app/fit/fits.h"
#include "webdriver.h"

namespace rig::web {
namespace {

using testing::RunningServer;
using testing::WebDriver;

class ReviewInBrowser : public testing::ReviewedSession {
 protected:
  void SetUp() override {
    const auto programs = testing::find_webdriver();
    if (!programs)
      GTEST_SKIP() << "chromium or chromedriver is not installed (apt-get install chromium "
                      "chromium-driver)";
    import_session();
    rejected_ = rejected_fit();
    browser_.emplace(programs->first, programs->second, dir_.path());
  }
  std::string cli_export(int64_t fit, const std::string& format) const {
    const auto r =
        rig({"export", std::to_string(id_), "--fit", std::to_string(fit), "--format", format});
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  }
  void keep_screenshot(const std::string& name) {
    const std::string png = browser_->screenshot_png();
    const testing::PixelStats stats = testing::pixel_stats(testing::decode_png(png));
    EXPECT_GT(stats.variance, 300.0) << name << ": the screenshot looks blank";
    if (const char* keep = std::getenv("RIG_SERVE_SCREENSHOTS"); keep && *keep)
      rig::testing::write_text(std::filesystem::path(keep) / (name + ".png"), png);
  }

  int64_t rejected_ = 0;
  std::optional<WebDriver> browser_;
};

TEST_F(ReviewInBrowser, AcceptsARejectedFitOnlyWithTheForceAndAReasonThenAGoodOne) {
  RunningServer server(options(true));
  WebDriver& b = *browser_;
  b.go(server.origin() + path_ + "?fit=" + std::to_string(rejected_));
  b.click("#accept-fit");
  ASSERT_TRUE(b.wait_for_url(path_ + "/accept?fit=" + std::to_string(rejected_))) << b.url();
  const std::string confirm = b.source();
  EXPECT_NE(confirm.find("id=\"accept-reasons\""), std::string::npos) << confirm;
  const db::FitRecord fit = store(app::StoreAccess::kRead).fit(id_, rejected_);
  EXPECT_NE(confirm.find(fit.reasons.at(0)), std::string::npos) << fit.reasons.at(0);
  keep_screenshot("serve-accept");
  // The browser does not send the form without the force box and a reason (both required).
  b.click("#accept-confirm");
  EXPECT_NE(b.url().find("/accept?fit="), std::string::npos) << b.url();
  EXPECT_FALSE(accepted());
  b.click("input[name=force]");
  b.type("textarea[name=reason]", "the carrier was swapped; see the notes");
  b.type("input[name=by]", "ana");
  b.click("#accept-confirm");
  ASSERT_TRUE(b.wait_for_url(path_ + "?fit=" + std::to_string(rejected_) + "#review"))
      << b.url() << "\n"
      << b.source();
  EXPECT_EQ(accepted(), rejected_);
  EXPECT_EQ(store(app::StoreAccess::kRead).fit(id_, rejected_).accepted_by, "ana");
  EXPECT_NE(store(app::StoreAccess::kRead)
                .events(id_)
                .back()
                .message.find("because: the carrier was swapped"),
            std::string::npos);
  EXPECT_NE(b.source().find("accepted, quality gates overridden by ana"), std::string::npos);

  b.go(server.origin() + path_ + "?fit=1");
  b.click("#accept-fit");
  ASSERT_TRUE(b.wait_for_url(path_ + "/accept?fit=1")) << b.url();
  EXPECT_FALSE(b.find("textarea[name=reason]").has_value());  // it passed its gates
  b.click("#accept-confirm");
  ASSERT_TRUE(b.wait_for_url(path_ + "?fit=1#review")) << b.url();
  EXPECT_EQ(accepted(), 1);
}

// The session page's other forms post from a real browser too: its Origin is this server's
// (with Referrer-Policy no-referrer chromium sent "Origin: null", and every write was 403).
TEST_F(ReviewInBrowser, TheTagFormSavesFromTheBrowser) {
  RunningServer server(options(true));
  WebDriver& b = *browser_;
  b.go(server.origin() + path_);
  b.type("input[name=add]", "golden");
  b.click("form[action$=\"/tags\"] button");
  EXPECT_TRUE(b.wait_for_text("<span class=\"tag\">golden</span>"));
  EXPECT_EQ(store(app::StoreAccess::kRead).tags(id_), std::vector<std::string>{"golden"})
      << b.source().substr(0, 3000);
}

TEST_F(ReviewInBrowser, DownloadsEveryFormatAsRigExportWritesIt) {
  accept_first_fit();
  RunningServer server(options(false));  // downloads are offered read-only too
  WebDriver& b = *browser_;
  b.go(server.origin() + path_ + "?fit=1");
  EXPECT_FALSE(b.find("#accept-fit").has_value());  // read-only: no accept
  keep_screenshot("serve-review");
  const db::SessionRecord session = store(app::StoreAccess::kRead).session(id_);
  for (const app::ExportFormat format : app::kExportFormats) {
    const std::string name(app::to_string(format));
    b.click("a.download[data-format=\"" + name + "\"]");
    const std::string file = app::export_file_name(session, 1, format);
    const std::string got = b.downloaded(file);
    EXPECT_FALSE(got.empty()) << name << ": no " << file << " in " << b.downloads();
    EXPECT_TRUE(got == cli_export(1, name)) << name << ": the download differs from rig export";
  }
}

TEST_F(ReviewInBrowser, OpensTheReportAndTheCertificateOfTheAcceptedFitOnly) {
  accept_first_fit();
  RunningServer server(options(false));
  WebDriver& b = *browser_;
  b.go(server.origin() + path_ + "?fit=1");
  b.click("#open-report");
  ASSERT_TRUE(b.wait_for_url(path_ + "/report.html?fit=1")) << b.url();
  const std::string report = b.source();
  for (const char* section : {"verdict", "errors", "residuals", "parameters", "provenance"})
    EXPECT_NE(report.find("<section id=\"" + std::string(section) + "\""), std::string::npos)
        << section;
  b.go(server.origin() + path_ + "?fit=1");
  b.click("#open-certificate");
  EXPECT_TRUE(b.wait_for_text("RIG-" + std::to_string(id_) + "-1"));
  // A fit the gates rejected, not the accepted one: the command's refusal.
  b.go(server.origin() + path_ + "?fit=" + std::to_string(rejected_));
  b.click("#open-certificate");
  EXPECT_TRUE(b.wait_for_text("fit " + std::to_string(rejected_) + " of session " +
                              std::to_string(id_) + " failed its quality gates"))
      << b.source();
}

}  // namespace
}  // namespace rig::web
