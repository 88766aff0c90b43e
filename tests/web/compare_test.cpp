// Two fits side by side, within a session and across two sessions of the same sensor: the
// parameters with their uncertainties, and each reading's after error under both.
#include <cmath>
#include <nlohmann/json.hpp>

#include "rig/app/fit/fits.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using nlohmann::json;
using testing::count;
using testing::RunningServer;
using testing::ServedDatabase;

class Compare : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    first_ = testing::import_and_fit(s, "MAG-0001");  // fit 1: affine, l2
    app::FitChoices huber;
    huber.loss = "huber";
    huber_fit_ = app::fit_and_store(s, first_, app::fit_request(huber, s.session(first_))).fit.id;
    again_ = testing::import_and_fit(s, "MAG-0001");       // the same sensor, another session
    other_ = testing::import_and_fit(s, "<b>FLUX-9</b>");  // another sensor
  }
  json api(RunningServer& server, const std::string& query, int status = 200) {
    const auto res = server.client()->Get("/api/compare?" + query);
    EXPECT_TRUE(res);
    if (!res) return nullptr;
    EXPECT_EQ(res->status, status) << res->body;
    return json::parse(res->body);
  }

  int64_t first_ = 0, huber_fit_ = 0, again_ = 0, other_ = 0;
};

TEST_F(Compare, TwoFitsOfASessionPairTheirParametersAndReadings) {
  RunningServer server(options());
  const std::string s = std::to_string(first_);
  const json c = api(server, "a=" + s + ":1&b=" + s + ":" + std::to_string(huber_fit_));
  EXPECT_EQ(c["a"]["fit"], 1);
  EXPECT_EQ(c["b"]["fit"], huber_fit_);
  EXPECT_EQ(c["b"]["result"]["loss"], "huber");
  const json& parameters = c["parameters"];
  ASSERT_EQ(parameters.size(), 12u);  // A11..A33, b1..b3 of both affine fits
  const json a_parameters = c["a"]["result"]["parameters"];
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const json& p = parameters[i];
    EXPECT_EQ(p["name"], a_parameters[i]["name"]);
    const double a = p["a"]["value"], b = p["b"]["value"];
    EXPECT_DOUBLE_EQ(p["difference"].get<double>(), b - a);
    const double se =
        std::hypot(p["a"]["std_error"].get<double>(), p["b"]["std_error"].get<double>());
    EXPECT_NEAR(p["sigmas"].get<double>(), std::abs(b - a) / se, 1e-12);
  }
  const json& readings = c["readings"];
  ASSERT_EQ(readings.size(), 8u);
  for (std::size_t i = 0; i < readings.size(); ++i) {
    EXPECT_EQ(readings[i]["a_after_nT"], c["a"]["result"]["readings"][i]["after_nT"]);
    EXPECT_EQ(readings[i]["b_after_nT"], c["b"]["result"]["readings"][i]["after_nT"]);
  }
  // Different fits: the robust loss moves the parameters.
  EXPECT_NE(parameters[9]["difference"], 0.0);
}

TEST_F(Compare, TwoSessionsOfOneSensorCompareAndOfTwoSensorsDoNot) {
  RunningServer server(options());
  const json c = api(server, "a=" + std::to_string(first_) + "&b=" + std::to_string(again_));
  EXPECT_EQ(c["a"]["fit"], huber_fit_);  // the latest, none being accepted
  EXPECT_EQ(c["b"]["session"], again_);
  for (const auto& p : c["parameters"]) EXPECT_TRUE(p["sigmas"].is_number()) << p;
  const json refused =
      api(server, "a=" + std::to_string(first_) + "&b=" + std::to_string(other_), 400);
  EXPECT_NE(refused["error"].get<std::string>().find("same sensor"), std::string::npos);
  EXPECT_EQ(api(server, "a=" + std::to_string(first_) + "&b=99", 404)["status"], 404);
  EXPECT_EQ(api(server, "a=1:x&b=2", 400)["status"], 400);
  EXPECT_EQ(api(server, "a=1", 400)["status"], 400);
}

TEST_F(Compare, ThePageShowsBothFitsParametersAndTheOverlaidAfterErrors) {
  RunningServer server(options());
  const std::string s = std::to_string(first_);
  const auto res = server.client()->Get("/compare?a=" + s + ":1&b=" + std::to_string(again_));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const std::string& html = res->body;
  for (const char* id : {"compare-summary", "compare-parameters", "compare-readings"})
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\""), std::string::npos) << id;
  EXPECT_EQ(count(html, "<tr data-parameter="), 12);
  EXPECT_EQ(count(html, "<tr data-reading="), 8);
  const std::string figure = html.substr(html.find("<section id=\"compare-readings\""));
  EXPECT_GT(count(figure, "<rect class=\"after\""), 0);
  EXPECT_GT(count(figure, "<rect class=\"cv\""), 0);
  // The session page links its other fits to a comparison with the one it shows.
  const auto session = server.client()->Get("/sessions/" + s);
  ASSERT_TRUE(session);
  EXPECT_NE(session->body.find("href=\"/compare?a=" + s + "%3A" + std::to_string(huber_fit_) +
                               "&amp;b=" + s + "%3A1\""),
            std::string::npos);
}

// An affine fit beside an attitude fit (issue 26: "937 sigmas" without a word): the page says
// at its top that the models differ and what each one describes, and neither it nor the JSON
// gives a difference or a sigma count for parameters that only share a name.
TEST_F(Compare, FitsOfTwoModelsSaySoAtTheTopAndGiveNoSigmas) {
  int64_t attitude_fit = 0;
  {
    db::Store s = store();
    app::FitChoices attitude;
    attitude.model = "attitude";
    attitude.lab_field = "30000,0,40000";
    attitude.chain = "+z,+x,+y";
    attitude_fit =
        app::fit_and_store(s, first_, app::fit_request(attitude, s.session(first_))).fit.id;
  }
  RunningServer server(options());
  const std::string query = "a=" + std::to_string(first_) + ":1&b=" + std::to_string(first_) + ":" +
                            std::to_string(attitude_fit);
  const json c = api(server, query);
  ASSERT_TRUE(c["models_differ"].is_string()) << c["models_differ"];
  const std::string notice = c["models_differ"];
  EXPECT_NE(notice.find("A is affine"), std::string::npos) << notice;
  EXPECT_NE(notice.find("B is attitude"), std::string::npos) << notice;
  ASSERT_FALSE(c["parameters"].empty());
  for (const auto& p : c["parameters"]) {
    EXPECT_TRUE(p["sigmas"].is_null()) << p;
    EXPECT_TRUE(p["difference"].is_null()) << p;
  }
  const auto res = server.client()->Get("/compare?" + query);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const std::string& html = res->body;
  const auto at = html.find("<p id=\"models-differ\" class=\"warning\">These fits are of two");
  ASSERT_NE(at, std::string::npos) << html;
  EXPECT_LT(at, html.find("<section id=\"compare-summary\""));  // at the top
  EXPECT_EQ(html.find("<th>sigmas</th>"), std::string::npos);
  EXPECT_EQ(html.find("<th>B - A</th>"), std::string::npos);
  // Two fits of one model keep their sigmas, and no such notice.
  const json same = api(server, "a=" + std::to_string(first_) + ":1&b=" + std::to_string(again_));
  EXPECT_TRUE(same["models_differ"].is_null());
}

TEST_F(Compare, ThePageEscapesTheSerial) {
  {
    db::Store s = store();
    testing::import_and_fit(s, "<b>FLUX-9</b>");
  }
  RunningServer server(options());
  const auto res = server.client()->Get("/compare?a=" + std::to_string(other_) +
                                        "&b=" + std::to_string(other_ + 1));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->body.find("<b>FLUX"), std::string::npos);
  EXPECT_NE(res->body.find("&lt;b&gt;FLUX-9&lt;/b&gt;"), std::string::npos);
}

// Each fit's standing beside its link, in its colour: one accepted over its failed gates is
// not green (issue 23).
TEST_F(Compare, ThePageShowsEachFitsStandingAndAnOverriddenOneInAWarningColour) {
  int64_t overridden = 0;
  {
    db::Store s = store();
    app::FitRequest request = app::fit_request({}, s.session(again_));
    request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT: REJECTED
    overridden = app::fit_and_store(s, again_, request).fit.id;
    app::accept_fit(s, again_, overridden, "ana", true, "a test of the colours");
  }
  RunningServer server(options());
  const auto res = server.client()->Get("/compare?a=" + std::to_string(first_) +
                                        ":1&b=" + std::to_string(again_));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_NE(res->body.find("<span class=\"status status-candidate\" data-fit=\"1\">candidate"),
            std::string::npos);
  EXPECT_NE(res->body.find("<span class=\"status status-overridden\" data-fit=\"" +
                           std::to_string(overridden) +
                           "\">accepted, quality gates overridden by ana at "),
            std::string::npos)
      << res->body;
}

}  // namespace
}  // namespace rig::web
