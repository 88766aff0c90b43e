// rig serve's pages in headless chromium, over HTTP from a server in the test: the DOM chromium
// builds has the rows and the report's figures, and the screenshots are not blank (their
// pixels vary: a blank page is one value).
//
// RIG_SERVE_SCREENSHOTS=DIR keeps the screenshots there (docs/serve-sessions.png and
// docs/serve-session.png).
#include <cstdlib>

#include "chromium.h"
#include "png_pixels.h"
#include "rig/app/run/demo.h"
#include "rig/app/review/report_html.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using testing::count;
using testing::RunningServer;
using testing::ServedDatabase;

class NoProgress final : public app::RunObserver {
 public:
  void progress(const procedures::Progress&) override {}
  void note(const std::string&) override {}
};

// The serialized DOM between <section id="id" and its </section> (sections do not nest).
std::string dom_section(const std::string& dom, std::string_view id) {
  const auto at = dom.find("<section id=\"" + std::string(id) + "\"");
  if (at == std::string::npos) return {};
  return dom.substr(at, dom.find("</section>", at) - at);
}

class PagesInBrowser : public ServedDatabase {
 protected:
  void SetUp() override {
    const auto program = rig::testing::find_chromium();
    if (!program) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
    chromium_.emplace(*program, dir_.path());
    // A whole run against the simulator (the paper's procedure: fit and test attitudes, so
    // that the report has every figure), then imports beside it.
    app::DemoRequest request;
    request.procedure = std::string(RIG_PROCEDURES_DIR) + "/paper.toml";
    request.speed = 50;
    request.database = db_path();
    request.tool_version = "test";
    procedures::StopRequest stop;
    NoProgress observer;
    const app::DemoResult demo = app::run_demo(request, stop, observer);
    ASSERT_TRUE(demo.run.report);
    run_ = demo.session_id;
    db::Store s = store(app::StoreAccess::kWrite);
    s.accept_fit(run_, demo.run.report->fit.id, "a. operator");
    s.set_sensor(run_, "FVM-400 #17", "test");
    s.add_tags(run_, std::vector<std::string>{"golden", "paper"}, "test");
    s.set_notes(run_, "Carrier: the steel block, 40 cm from the sensor.", "test");
    for (const char* sensor : {"FVM-400 #18", "<script>alert(1)</script>", "MAG-0003"})
      testing::import_and_fit(s, sensor);
  }

  // Checks a screenshot of `path` and returns its PNG.
  std::string expect_painted(RunningServer& server, const std::string& path,
                             const std::string& name, int height) {
    const std::string png =
        chromium_->screenshot(server.origin() + path, dir_ / (name + ".png"), height);
    const testing::Pixels pixels = testing::decode_png(png);
    EXPECT_EQ(pixels.width, 1200u);
    EXPECT_EQ(pixels.height, static_cast<unsigned>(height));
    const testing::PixelStats stats = testing::pixel_stats(pixels);
    // A blank page is one value (variance 0, nothing painted). Measured on these pages
    // (chromium 1xx, Debian 12): variance about 1500-3000, 5-15 % of the pixels painted.
    EXPECT_GT(stats.variance, 300.0) << name << ": the screenshot looks blank";
    EXPECT_GT(stats.painted_fraction, 0.02) << name << ": the screenshot looks blank";
    if (const char* keep = std::getenv("RIG_SERVE_SCREENSHOTS"); keep && *keep)
      rig::testing::write_text(std::filesystem::path(keep) / (name + ".png"), png);
    return png;
  }

  std::optional<rig::testing::Chromium> chromium_;
  int64_t run_ = 0;
};

TEST_F(PagesInBrowser, TheSessionsPageShowsARowPerSessionAndIsPainted) {
  RunningServer server(options());
  const std::string dom = chromium_->dump_dom(server.origin() + "/");
  EXPECT_EQ(count(dom, "<tr data-session="), 4);
  EXPECT_NE(dom.find("FVM-400 #17"), std::string::npos);
  EXPECT_EQ(count(dom, "<td>paper</td>"), 1);  // the run's procedure; the imports ran none
  EXPECT_NE(dom.find("golden"), std::string::npos);
  EXPECT_EQ(dom.find("<script>alert"), std::string::npos);
  EXPECT_NE(dom.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  expect_painted(server, "/", "serve-sessions", 700);
}

TEST_F(PagesInBrowser, ASessionPageShowsItsStepsFitsAndTheReportsFiguresAndIsPainted) {
  RunningServer server(options());
  const std::string path = "/sessions/" + std::to_string(run_);
  const std::string dom = chromium_->dump_dom(server.origin() + path);
  const db::SessionRecord record = store(app::StoreAccess::kRead).session(run_);
  EXPECT_EQ(count(dom, "<tr data-step="), record.steps);
  EXPECT_GE(count(dom, "<tr class=\"accepted selected\" data-fit="), 1);
  for (const auto id : app::kReportHtmlFigureSections) {
    const std::string section = dom_section(dom, id);
    ASSERT_FALSE(section.empty()) << id;
    EXPECT_GT(count(section, "<svg"), 0) << id;
    EXPECT_GT(count(section, "<rect") + count(section, "<circle") + count(section, "<path"), 0)
        << id;
  }
  EXPECT_NE(dom.find("Carrier: the steel block"), std::string::npos);
  expect_painted(server, path, "serve-session", 3000);
}

}  // namespace
}  // namespace rig::web
