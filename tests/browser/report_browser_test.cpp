// The HTML report as a browser sees it. Chromium parses the page (--dump-dom prints the DOM it
// built) and paints it (--screenshot): every figure must be an <svg> element with marks in the
// DOM, and the picture must not be blank.
//
// RIG_REPORT_SCREENSHOT=path keeps the run's screenshot there (docs/report.png), and its page
// beside it (.html).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>

#include "chromium.h"
#include "generated_readings.h"
#include "process.h"
#include "rig/app/common/store_access.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/review/report_html.h"
#include "rig/app/run/demo.h"
#include "rig/db/csv_import.h"

namespace rig::app {
namespace {

namespace fs = std::filesystem;
using rig::testing::Chromium;
using rig::testing::find_chromium;
using rig::testing::TempDir;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The serialized DOM between <section id="id" and its </section> (sections do not nest).
std::string dom_section(const std::string& dom, std::string_view id) {
  const auto at = dom.find("<section id=\"" + std::string(id) + "\"");
  if (at == std::string::npos) return {};
  return dom.substr(at, dom.find("</section>", at) - at);
}

// Every <svg> of the section has marks: rect, circle or path elements.
void expect_figures_with_marks(const std::string& dom, std::string_view id) {
  const std::string section = dom_section(dom, id);
  ASSERT_FALSE(section.empty()) << "no section " << id;
  ASSERT_GT(count(section, "<svg"), 0) << id;
  for (auto at = section.find("<svg"); at != std::string::npos; at = section.find("<svg", at + 1)) {
    const std::string svg = section.substr(at, section.find("</svg>", at) - at);
    const int marks = count(svg, "<rect") + count(svg, "<circle") + count(svg, "<path");
    EXPECT_GT(marks, 0) << id << ": an <svg> without marks";
  }
}

// PNG: the signature, then IHDR (width and height, big-endian, at bytes 16 and 20).
void expect_png_of_size(const std::string& png, unsigned width, unsigned height) {
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n");
  const auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), width);
  EXPECT_EQ(be32(20), height);
}

class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto program = find_chromium();
    if (!program) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
    chromium_.emplace(*program, dir_.path());
  }

  fs::path write_page(const std::string& name, const std::string& html) {
    const fs::path page = dir_ / name;
    rig::testing::write_text(page, html);
    return page;
  }

  // A blank page's screenshot, taken the same way: what "nothing painted" compresses to.
  std::size_t blank_png_size() {
    static std::size_t size = 0;  // one browser start per test program is enough
    if (size) return size;
    const fs::path page = write_page("blank.html", "<!DOCTYPE html><html><body></body></html>");
    const std::string png = chromium_->screenshot("file://" + page.string(), dir_ / "blank.png");
    expect_png_of_size(png, 1200, 3000);
    return size = png.size();
  }

  // The DOM chromium built from the page, after checking it and the page's screenshot.
  std::string expect_rendered_report(const fs::path& page, const std::string& name) {
    const std::string dom = chromium_->dump_dom("file://" + page.string());
    for (const auto id : kReportHtmlSections)
      EXPECT_NE(dom.find("<section id=\"" + std::string(id) + "\""), std::string::npos) << id;
    EXPECT_EQ(dom.find("<script"), std::string::npos);
    EXPECT_EQ(dom.find("<img"), std::string::npos);
    for (const auto id : {"errors", "residuals", "coverage"}) expect_figures_with_marks(dom, id);

    const std::string png =
        chromium_->screenshot("file://" + page.string(), dir_ / (name + ".png"));
    expect_png_of_size(png, 1200, 3000);
    // A PNG of a blank page is mostly one repeated scanline and compresses to almost nothing.
    // Measured (chromium 156, Debian 12): the blank page 16.7 kB, the imported report 262 kB,
    // the run's 226 kB. Four times the blank page leaves a margin of three either way.
    EXPECT_GT(png.size(), 4 * blank_png_size()) << "the screenshot looks blank";
    screenshot_ = png;
    return dom;
  }

  TempDir dir_;
  std::optional<Chromium> chromium_;
  std::string screenshot_;
};

// An imported session whose labels and sensor serial try to break out of the page.
TEST_F(ReportInBrowser, ShowsEveryFigureOfAnImportedFitAndRunsNoInjectedMarkup) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const std::string file = std::string(RIG_TEST_DATA_DIR) + "/paper-table1.csv";
  db::ParsedCsv parsed = db::parse_reading_csv(file);
  parsed.pairs[0].label = "<script>alert(1)</script>";
  parsed.pairs[1].label = "\"><img src=x onerror=alert(1)>";
  db::ImportOptions options;
  options.sensor = "\"><img src=x onerror=alert(1)><script>alert(2)</script>";
  const int64_t id = db::import_readings(store, file, parsed, options).session_id;
  const Report report = fit_and_store(store, id, fit_request({}, store.session(id)));
  const fs::path page = write_page(
      "report.html",
      render_report_html(report, store, ReportVerdict{"candidate", {"<b>not bold</b>"}}, "test"));
  const std::string dom = expect_rendered_report(page, "import");
  EXPECT_EQ(dom.find("<b>"), std::string::npos);
  EXPECT_NE(dom.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
}

// A fit of 10^5 readings (issue 25): the bounded page, its figures density plots, renders
// with every section and figure, and stays small.
TEST_F(ReportInBrowser, ShowsEveryFigureOfAHundredThousandReadings) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const int64_t id = rig::testing::import_generated(store, 100000);
  const std::string html = render_report_html(load_report(store, id), store, std::nullopt, "test");
  EXPECT_LT(html.size(), 2'000'000u);
  const std::string dom = expect_rendered_report(write_page("large.html", html), "large");
  EXPECT_EQ(count(dom_section(dom, "errors"), "class=\"chart density\""), 3);
  EXPECT_EQ(count(dom_section(dom, "coverage"), "sphere-map density"), 1);
  EXPECT_NE(dom_section(dom, "errors").find("Readings 1 to 50 of 100000"), std::string::npos);
}

class NoProgress final : public RunObserver {
 public:
  void progress(const procedures::Progress&) override {}
  void note(const std::string&) override {}
};

// A whole run against the simulator: the paper's fit and test attitudes, so that the page has
// every figure, the timeline too.
TEST_F(ReportInBrowser, ShowsTheTimelineOfARunAgainstTheSimulator) {
  DemoRequest request;
  request.procedure = std::string(RIG_PROCEDURES_DIR) + "/paper.toml";
  request.speed = 50;
  request.database = dir_ / "run.db";
  request.tool_version = "test";
  procedures::StopRequest stop;
  NoProgress observer;
  const DemoResult demo = run_demo(request, stop, observer);
  ASSERT_TRUE(demo.run.report);
  db::Store store = open_store(dir_ / "run.db", StoreAccess::kWrite);
  store.accept_fit(demo.session_id, demo.run.report->fit.id, "a. operator");
  const Report report = load_report(store, demo.session_id);
  const fs::path page =
      write_page("run.html", render_report_html(report, store, std::nullopt, "test"));
  expect_figures_with_marks(expect_rendered_report(page, "run"), "timeline");
  if (const char* keep = std::getenv("RIG_REPORT_SCREENSHOT"); keep && *keep) {
    rig::testing::write_text(keep, screenshot_);
    rig::testing::write_text(fs::path(keep).replace_extension(".html"),
                             rig::testing::read_text(page));
  }
}

}  // namespace
}  // namespace rig::app
