// The pages as HTML: the sessions list and a session, every text a user wrote escaped, and no
// path that reaches outside the routes.
#include "rig/app/fit/fits.h"
#include "rig/app/review/report_html.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using testing::count;
using testing::RunningServer;
using testing::ServedDatabase;

constexpr const char* kSerialXss = "\"><img src=x onerror=alert(1)><script>alert(2)</script>";
constexpr const char* kNoteXss = "</div><script>alert('note')</script><b onclick=\"x\">";

class Pages : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    plain_ = testing::import_and_fit(s, "MAG-0001", "bolted on the left");
    xss_ = testing::import_and_fit(s, kSerialXss, kNoteXss);
    s.add_tags(xss_, std::vector<std::string>{"<i>tag</i>"}, "test");
    s.accept_fit(plain_, s.fit(plain_).id, "a. operator");
  }
  std::string page(RunningServer& server, const std::string& path, int status = 200) {
    const auto res = server.client()->Get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return {};
    EXPECT_EQ(res->status, status) << path;
    return res->body;
  }
  // No markup a user wrote came through: no script element, no injected element or attribute
  // (the payloads are on the page as text, "onerror=" and all, which is what escaping means).
  static void expect_nothing_injected(const std::string& html) {
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("<img"), std::string::npos);
    EXPECT_EQ(html.find("<b onclick"), std::string::npos);
    EXPECT_EQ(html.find("<i>tag"), std::string::npos);
  }

  int64_t plain_ = 0, xss_ = 0;
};

TEST_F(Pages, TheSessionsListHasARowPerSessionWithItsLinkAndEscapesTheSerial) {
  RunningServer server(options());
  const std::string html = page(server, "/");
  EXPECT_EQ(count(html, "<tr data-session="), 2);
  EXPECT_NE(html.find("href=\"/sessions/" + std::to_string(plain_) + "\""), std::string::npos);
  EXPECT_NE(html.find("MAG-0001"), std::string::npos);
  EXPECT_NE(html.find("&quot;&gt;&lt;img src=x onerror=alert(1)&gt;&lt;script&gt;alert(2)"),
            std::string::npos);
  expect_nothing_injected(html);
  EXPECT_NE(html.find("sessions 1 to 2 of 2"), std::string::npos);
}

TEST_F(Pages, TheSessionsListFiltersAndKeepsItsFiltersInThePagerLinks) {
  {
    db::Store s = store();
    db::Transaction transaction(s.database());
    for (int i = 0; i < 120; ++i)
      s.create_session(
          {.source = "run", .sensor = "BULK-" + std::to_string(i), .tool_version = "t"});
    transaction.commit();
  }
  RunningServer server(options());
  const std::string html = page(server, "/?sensor=BULK&limit=50&offset=50");
  EXPECT_EQ(count(html, "<tr data-session="), 50);
  EXPECT_NE(html.find("sessions 51 to 100 of 120"), std::string::npos);
  EXPECT_NE(html.find("href=\"/?sensor=BULK&amp;limit=50&amp;offset=100\""), std::string::npos);
  EXPECT_NE(html.find("href=\"/?sensor=BULK&amp;limit=50\""), std::string::npos);  // previous
  EXPECT_EQ(html.find("MAG-0001"), std::string::npos);
  EXPECT_NE(page(server, "/?status=bogus", 400).find("status: &#39;bogus&#39;"), std::string::npos);
}

TEST_F(Pages, ASessionShowsItsStepsFitsNotesTagsAndTheAcceptedFitsReportInline) {
  RunningServer server(options());
  const std::string html = page(server, "/sessions/" + std::to_string(plain_));
  EXPECT_EQ(count(html, "<tr data-step="), 16);
  EXPECT_EQ(count(html, "<tr class=\"accepted selected\" data-fit="), 1);
  EXPECT_NE(html.find("accepted by a. operator"), std::string::npos);
  EXPECT_NE(html.find("bolted on the left"), std::string::npos);
  for (const char* id : {"verdict", "errors", "residuals", "coverage", "parameters", "provenance"})
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\""), std::string::npos) << id;
  EXPECT_GE(count(html, "<svg"), 3);
  EXPECT_EQ(html.find("method=\"post\""), std::string::npos);  // read-only: nothing to post
}

// Issue 25: the report's reading table a page at a time (reading_offset, reading_limit), the
// worst beside it, and links to the pages before and after; offset and limit page the steps.
TEST_F(Pages, ASessionPagesItsReportsReadingTable) {
  RunningServer server(options());
  const std::string id = std::to_string(plain_);
  const std::string html = page(server, "/sessions/" + id + "?reading_offset=2&reading_limit=3");
  EXPECT_NE(html.find("Readings 3 to 5 of 8"), std::string::npos);
  EXPECT_NE(html.find("class=\"worst-readings\""), std::string::npos);
  const std::string fit = std::to_string(store().fit(plain_).id);
  const std::string link = "/sessions/" + id + "?fit=" + fit + "&amp;reading_offset=";
  EXPECT_NE(html.find(link + "0&amp;reading_limit=3#errors\">previous<"), std::string::npos);
  EXPECT_NE(html.find(link + "5&amp;reading_limit=3#errors\">next<"), std::string::npos);
  EXPECT_EQ(count(html, "<tr data-step="), 16) << "the steps are not paged by it";
  page(server, "/sessions/" + id + "?reading_limit=0", 400);
}

// The slice of the sessions list's row of `session`.
std::string session_row(const std::string& html, int64_t session) {
  const auto at = html.find("<tr data-session=\"" + std::to_string(session) + "\"");
  if (at == std::string::npos) return {};
  return html.substr(at, html.find("</tr>", at) - at);
}

// Issue 23: the accepted fit is the one the list and the session's summary show, a newer
// candidate beside it; a fit accepted over its failed gates is not green, and says why.
TEST_F(Pages, ShowTheAcceptedFitWithANewerCandidateAndAnOverriddenFitInAWarningColour) {
  int64_t accepted = 0, newer = 0, overridden = 0, forced_session = 0;
  {
    db::Store s = store();
    accepted = s.fit(plain_).id;
    newer = app::fit_and_store(s, plain_, app::fit_request({}, s.session(plain_))).fit.id;
    forced_session = testing::import_and_fit(s, "MAG-0002");
    app::FitRequest request = app::fit_request({}, s.session(forced_session));
    request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT: REJECTED
    overridden = app::fit_and_store(s, forced_session, request).fit.id;
    app::accept_fit(s, forced_session, overridden, "ana", true, "a test of the colours");
  }
  RunningServer server(options());
  const std::string list = page(server, "/");
  const std::string plain_row = session_row(list, plain_);
  EXPECT_NE(plain_row.find("<td class=\"fit status-accepted\""), std::string::npos) << plain_row;
  EXPECT_NE(plain_row.find(">" + std::to_string(accepted) + " affine, accepted"), std::string::npos)
      << plain_row;
  EXPECT_NE(plain_row.find("<td class=\"newer status-candidate\">fit " + std::to_string(newer)),
            std::string::npos)
      << plain_row;
  const std::string forced_row = session_row(list, forced_session);
  EXPECT_NE(forced_row.find("<td class=\"fit status-overridden\""), std::string::npos)
      << forced_row;
  EXPECT_NE(forced_row.find("is above the procedure&#39;s max_after_rms_nT 10.0 nT"),
            std::string::npos)
      << forced_row;
  EXPECT_EQ(forced_row.find("status-accepted"), std::string::npos) << forced_row;

  const std::string plain_page = page(server, "/sessions/" + std::to_string(plain_));
  EXPECT_NE(plain_page.find("<dd class=\"fit status-accepted\" id=\"the-fit\">fit " +
                            std::to_string(accepted)),
            std::string::npos);
  EXPECT_NE(plain_page.find("<dd class=\"newer status-candidate\" id=\"newer-candidate\">fit " +
                            std::to_string(newer)),
            std::string::npos);
  const std::string forced_page = page(server, "/sessions/" + std::to_string(forced_session));
  EXPECT_EQ(count(forced_page, "<tr class=\"overridden selected\" data-fit="), 1);
  EXPECT_EQ(count(forced_page, "<tr class=\"accepted"), 0);
  EXPECT_NE(forced_page.find("<td class=\"status-overridden\">accepted, quality gates overridden "
                             "by ana at "),
            std::string::npos);
  EXPECT_NE(forced_page.find("<span class=\"status status-overridden\">accepted, quality gates "
                             "overridden</span>"),
            std::string::npos);  // the report's verdict
  // The warning colour is its own, not the accepted green.
  const std::string css = app::report_html_css();
  EXPECT_NE(css.find(".status-overridden { background: #ffe0b2"), std::string::npos);
}

TEST_F(Pages, ASessionPageEscapesTheSerialTheNoteAndTheTags) {
  RunningServer server(options());
  const std::string html = page(server, "/sessions/" + std::to_string(xss_));
  expect_nothing_injected(html);
  EXPECT_NE(html.find("&lt;/div&gt;&lt;script&gt;alert(&#39;note&#39;)&lt;/script&gt;"),
            std::string::npos);
  EXPECT_NE(html.find("&lt;i&gt;tag&lt;/i&gt;"), std::string::npos);
}

TEST_F(Pages, AreServedWithAPolicyThatRunsNoScriptOfAnyoneElse) {
  RunningServer server(options());
  const auto res = server.client()->Get("/sessions/" + std::to_string(plain_));
  ASSERT_TRUE(res);
  const std::string csp = res->get_header_value("Content-Security-Policy");
  EXPECT_NE(csp.find("default-src 'none'"), std::string::npos);
  EXPECT_EQ(csp.find("unsafe-inline'; script"), std::string::npos);
  EXPECT_EQ(res->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(res->get_header_value("X-Frame-Options"), "DENY");
}

// No route serves a file from disk, and no spelling of a path climbs out of the routes.
TEST_F(Pages, NoPathReachesAFileOutsideTheRoutes) {
  std::filesystem::create_symlink("/etc/passwd", dir_ / "passwd");
  RunningServer server(options());
  for (const std::string& path : std::vector<std::string>{
           "/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
           "/..%2f..%2f..%2fetc%2fpasswd", "/sessions/..%2f..%2f..%2fetc%2fpasswd",
           "/sessions/1/../../../etc/passwd", "/sessions/%2e%2e%5c%2e%2e%5cetc%5cpasswd", "/passwd",
           "/rig.db", "/static/../rig.db", "/sessions/1%00",
           "/api/sessions/1%2f..%2f..%2frig.db"}) {
    const auto res = server.client()->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_TRUE(res->status == 404 || res->status == 400) << path << ": " << res->status;
    EXPECT_EQ(res->body.find("root:"), std::string::npos) << path;
    EXPECT_EQ(res->body.find("SQLite format"), std::string::npos) << path;
  }
}

TEST_F(Pages, AnUnknownSessionIsANotFoundPage) {
  RunningServer server(options());
  const std::string html = page(server, "/sessions/4242", 404);
  EXPECT_NE(html.find("no session 4242"), std::string::npos);
}

}  // namespace
}  // namespace rig::web
