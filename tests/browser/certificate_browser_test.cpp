// The certificate as a browser prints it: Chromium headless renders the page and prints it to
// PDF (--print-to-pdf), which must be one page of A4; the DOM has every section and nothing a
// sensor's name could inject.
//
// RIG_CERTIFICATE_SCREENSHOT=path keeps the run's screenshot there (docs/certificate.png).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "chromium.h"
#include "process.h"
#include "rig/app/common/store_access.h"
#include "rig/app/export/certificate.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fits.h"
#include "rig/app/run/demo.h"
#include "rig/db/csv_import.h"

namespace rig::app {
namespace {

namespace fs = std::filesystem;
using rig::testing::Chromium;
using rig::testing::find_chromium;
using rig::testing::TempDir;

class QuietRun final : public RunObserver {
 public:
  void progress(const procedures::Progress&) override {}
  void note(const std::string&) override {}
};

// Page objects of a PDF: "/Type /Page" (not "/Type /Pages", the tree above them).
int pdf_pages(const std::string& pdf) {
  const std::regex page(R"(/Type\s*/Page(?![a-zA-Z]))");
  return static_cast<int>(
      std::distance(std::sregex_iterator(pdf.begin(), pdf.end(), page), std::sregex_iterator()));
}

class CertificateInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto program = find_chromium();
    if (!program) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
    chromium_.emplace(*program, dir_.path());
  }

  // Prints `page` to PDF as a person would from the browser, and returns the PDF's bytes.
  std::string print_to_pdf(const fs::path& page) {
    const fs::path pdf = dir_.path() / (page.stem().string() + ".pdf");
    const auto result = rig::testing::run_process(chromium_->command(
        {"--print-to-pdf=" + pdf.string(), "--no-pdf-header-footer", "file://" + page.string()}));
    EXPECT_EQ(result.status, 0) << result.err;
    return rig::testing::read_text(pdf);
  }

  fs::path write_page(const std::string& name, const Certificate& certificate) {
    const fs::path page = dir_.path() / name;
    rig::testing::write_text(page, render_certificate_html(certificate));
    return page;
  }

  TempDir dir_;
  std::optional<Chromium> chromium_;
};

// A whole run against the simulator (profile, procedure, held-out test attitudes): the page
// with every field filled in.
TEST_F(CertificateInBrowser, OfARunPrintsAsOnePageWithEverySection) {
  DemoRequest request;
  request.procedure = std::string(RIG_PROCEDURES_DIR) + "/paper.toml";
  request.speed = 50;
  request.database = dir_.path() / "run.db";
  request.tool_version = "test";
  procedures::StopRequest stop;
  QuietRun observer;
  const DemoResult demo = run_demo(request, stop, observer);
  ASSERT_TRUE(demo.run.report);
  db::Store store = open_store(dir_.path() / "run.db", StoreAccess::kWrite);
  store.accept_fit(demo.session_id, demo.run.report->fit.id, "a. approver");
  const Certificate certificate = make_certificate(store, demo.session_id, "test");
  ASSERT_EQ(certificate.results.size(), 2u);  // fit and held-out test
  const fs::path page = write_page("certificate.html", certificate);

  const std::string pdf = print_to_pdf(page);
  ASSERT_EQ(pdf.rfind("%PDF", 0), 0u) << "not a PDF";
  EXPECT_EQ(pdf_pages(pdf), 1) << "the certificate must print as one page";

  const std::string dom = chromium_->dump_dom("file://" + page.string());
  for (const char* id : {"item", "method", "correction", "results", "signatures"})
    EXPECT_NE(dom.find("<section id=\"" + std::string(id) + "\""), std::string::npos) << id;
  EXPECT_NE(dom.find("test (held out)"), std::string::npos);
  EXPECT_NE(dom.find(certificate.profile_sha256), std::string::npos);
  EXPECT_EQ(dom.find("<script"), std::string::npos);

  // A4 at 96 dpi is 794 x 1123 px.
  const fs::path png = dir_.path() / "certificate.png";
  const std::string shot = chromium_->screenshot("file://" + page.string(), png, 1123);
  EXPECT_GT(shot.size(), 20000u) << "the screenshot looks blank";
  if (const char* keep = std::getenv("RIG_CERTIFICATE_SCREENSHOT"); keep && *keep) {
    const auto small = rig::testing::run_process(
        chromium_->command({"--screenshot=" + std::string(keep), "--window-size=794,1123",
                            "--hide-scrollbars", "file://" + page.string()}));
    EXPECT_EQ(small.status, 0) << small.err;
  }
}

// A sensor name that tries to break out of the page is text on it, and the page stays one page.
TEST_F(CertificateInBrowser, ShowsAHostileSensorNameAsText) {
  db::Store store = open_store(dir_.path() / "rig.db", StoreAccess::kCreate);
  const std::string file = std::string(RIG_TEST_DATA_DIR) + "/paper-table1.csv";
  db::ImportOptions options;
  options.sensor = "\"><img src=x onerror=alert(1)><script>alert(2)</script>";
  const int64_t id =
      db::import_readings(store, file, db::parse_reading_csv(file), options).session_id;
  const Report report = fit_and_store(store, id, fit_request({}, store.session(id)));
  store.accept_fit(id, report.fit.id, "<b>approver</b>");
  const fs::path page = write_page("hostile.html", make_certificate(store, id, "test"));
  const std::string dom = chromium_->dump_dom("file://" + page.string());
  EXPECT_EQ(dom.find("<script"), std::string::npos);
  EXPECT_EQ(dom.find("<img"), std::string::npos);
  EXPECT_EQ(dom.find("<b>"), std::string::npos);
  EXPECT_NE(dom.find("&lt;script&gt;alert(2)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(pdf_pages(print_to_pdf(page)), 1);
}

// A fit REJECTED by its gates, accepted with --force and certified with --force: the stamp is
// in the heading the browser builds, with the reasons and who overrode them, and the page is
// still one page (issue 23).
TEST_F(CertificateInBrowser, OfAFitWhoseGatesWereOverriddenShowsTheStampInItsHeading) {
  db::Store store = open_store(dir_.path() / "rig.db", StoreAccess::kCreate);
  const std::string file = std::string(RIG_TEST_DATA_DIR) + "/paper-table1.csv";
  const int64_t id = db::import_readings(store, file, db::parse_reading_csv(file), {}).session_id;
  FitRequest request = fit_request({}, store.session(id));
  request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT: REJECTED
  const Report rejected = fit_and_store(store, id, request);
  accept_fit(store, id, rejected.fit.id, "ana", true, "released for a test");
  const fs::path page =
      write_page("overridden.html", make_certificate(store, id, "test", {std::nullopt, true}));
  const std::string dom = chromium_->dump_dom("file://" + page.string());
  const std::string heading = dom.substr(0, dom.find("</header>"));
  EXPECT_NE(heading.find("<div class=\"stamp\" id=\"gates-overridden\">"), std::string::npos)
      << heading;
  EXPECT_NE(heading.find("quality gates overridden"), std::string::npos) << heading;
  EXPECT_NE(heading.find("overridden by ana at "), std::string::npos) << heading;
  EXPECT_NE(heading.find("<span class=\"reason\">after RMS on the fit set 155.9 nT is above the"),
            std::string::npos)
      << heading;
  EXPECT_EQ(pdf_pages(print_to_pdf(page)), 1);
}

}  // namespace
}  // namespace rig::app
