// The JSON API under /api/ gives the objects of the command line's --json: each test asks the
// server and the real `rig` executable the same question about the same database.
#include <nlohmann/json.hpp>

#include "web_test_util.h"

namespace rig::web {
namespace {

using nlohmann::json;
using testing::RunningServer;
using testing::ServedDatabase;

class Api : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    first_ = testing::import_and_fit(s, "MAG-0001", "the paper's Table 1");
    second_ = testing::import_and_fit(s, "FLUX-7");
    s.add_tags(second_, std::vector<std::string>{"golden"}, "test");
  }
  json get(RunningServer& server, const std::string& path, int status = 200) {
    const auto res = server.client()->Get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return nullptr;
    EXPECT_EQ(res->status, status) << path << ": " << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
    return json::parse(res->body);
  }
  json cli(std::vector<std::string> args) const {
    args.insert(args.begin(), {RIG_BINARY, "--json", "--db", db_path().string()});
    const auto r = rig::testing::run_process(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return json::parse(r.out);
  }

  int64_t first_ = 0, second_ = 0;
};

TEST_F(Api, SessionsAreTheObjectsOfRigSessionsNewestFirstWithTheTotal) {
  RunningServer server(options());
  const json page = get(server, "/api/sessions");
  EXPECT_EQ(page["total"], 2);
  EXPECT_EQ(page["offset"], 0);
  EXPECT_EQ(page["limit"], 50);
  const json listed = cli({"sessions"})["sessions"];
  ASSERT_EQ(page["sessions"].size(), 2u);
  EXPECT_EQ(page["sessions"][0], listed[1]);
  EXPECT_EQ(page["sessions"][1], listed[0]);
  EXPECT_EQ(page["sessions"][0]["tags"], json::array({"golden"}));
}

TEST_F(Api, SessionsAreFilteredAndPaged) {
  RunningServer server(options());
  EXPECT_EQ(get(server, "/api/sessions?sensor=MAG")["sessions"][0]["id"], first_);
  EXPECT_EQ(get(server, "/api/sessions?sensor=MAG")["total"], 1);
  EXPECT_EQ(get(server, "/api/sessions?tag=golden")["sessions"][0]["id"], second_);
  EXPECT_EQ(get(server, "/api/sessions?status=completed")["total"], 2);
  EXPECT_EQ(get(server, "/api/sessions?status=running")["total"], 0);
  EXPECT_EQ(get(server, "/api/sessions?procedure=paper")["total"], 0);  // imports ran none
  EXPECT_EQ(get(server, "/api/sessions?from=2000-01-01&to=2999-12-31")["total"], 2);
  EXPECT_EQ(get(server, "/api/sessions?to=2000-01-01")["total"], 0);
  const json second_page = get(server, "/api/sessions?offset=1&limit=1");
  EXPECT_EQ(second_page["total"], 2);
  ASSERT_EQ(second_page["sessions"].size(), 1u);
  EXPECT_EQ(second_page["sessions"][0]["id"], first_);
}

TEST_F(Api, BadFilterValuesAreABadRequestNamingTheParameter) {
  RunningServer server(options());
  for (const std::string query : {"status=finished", "from=2026-13-01", "to=yesterday",
                                  "limit=100000", "offset=-1", "limit=ten"}) {
    const json error = get(server, "/api/sessions?" + query, 400);
    const std::string name = query.substr(0, query.find('='));
    EXPECT_NE(error["error"].get<std::string>().find(name), std::string::npos) << error;
    EXPECT_EQ(error["status"], 400);
  }
}

TEST_F(Api, ASessionItsStepsItsFitsAndItsReportAreTheCommandLinesJson) {
  RunningServer server(options());
  const std::string id = std::to_string(first_);
  json shown = cli({"show", id});
  const json session = get(server, "/api/sessions/" + id);
  const json steps = shown["steps"];
  shown["steps"] = session["steps"];  // rig show --json: the array in place of the count
  EXPECT_EQ(session, shown);
  EXPECT_EQ(session["steps"], 16);

  const json all = get(server, "/api/sessions/" + id + "/steps");
  EXPECT_EQ(all["total"], 16);
  EXPECT_EQ(all["steps"], steps);
  const json page = get(server, "/api/sessions/" + id + "/steps?offset=14&limit=5");
  ASSERT_EQ(page["steps"].size(), 2u);
  EXPECT_EQ(page["steps"][0], steps[14]);

  EXPECT_EQ(get(server, "/api/sessions/" + id + "/fits"), cli({"fits", id}));
  EXPECT_EQ(get(server, "/api/sessions/" + id + "/report"), cli({"report", id}));
  const int64_t fit = cli({"fits", id})["fits"][0]["id"].get<int64_t>();
  EXPECT_EQ(get(server, "/api/sessions/" + id + "/fits/" + std::to_string(fit) + "/report"),
            cli({"report", id, "--fit", std::to_string(fit)}));
}

TEST_F(Api, UnknownSessionsFitsAndPathsAreNotFoundInJson) {
  RunningServer server(options());
  for (const std::string& path : std::vector<std::string>{
           "/api/sessions/999", "/api/sessions/999/steps", "/api/sessions/999/fits",
           "/api/sessions/" + std::to_string(first_) + "/fits/999/report", "/api/nothing",
           "/api/sessions/99999999999999999999999"}) {
    const json error = get(server, path, 404);
    EXPECT_EQ(error["status"], 404) << path;
  }
}

// Issue 24, finding 8: bytes that are not UTF-8 once decoded (%FF) in a query or a path are
// the client's error, told in JSON as every API error, not a 500 in plain text. So are the
// server's refusals before routing: a method it does not serve, a Host that is not its own.
TEST_F(Api, EveryErrorIsJsonIncludingBadEncodingsAndRefusalsBeforeRouting) {
  RunningServer server(options());
  auto client = server.client();
  const auto expect_json_error = [](const httplib::Result& res, int status,
                                    const std::string& what) {
    ASSERT_TRUE(res) << what;
    EXPECT_EQ(res->status, status) << what << ": " << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << what;
    const json body = json::parse(res->body, nullptr, false);
    ASSERT_TRUE(body.is_object()) << what << ": " << res->body;
    EXPECT_EQ(body["status"], status) << what;
    EXPECT_TRUE(body["error"].is_string()) << what;
  };
  for (const std::string path :
       {"/api/sessions?status=%FF", "/api/sessions?sensor=%C3%28", "/api/sessions?%FF=1",
        "/api/sessions/1/steps?offset=%ED%A0%80", "/api/sessions/%FF", "/api/compare?a=%FF"})
    expect_json_error(client->Get(path), 400, path);
  const auto status = client->Get("/api/sessions?status=%FF");
  ASSERT_TRUE(status);
  EXPECT_NE(status->body.find("'status'"), std::string::npos) << status->body;
  expect_json_error(client->Put("/api/sessions", "{}", "application/json"), 405, "PUT");
  expect_json_error(client->Get("/api/sessions", {{"Host", "evil.example"}}), 421, "Host");
  // A page with the same fault is refused with a page.
  const auto page = client->Get("/?sensor=%FF");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 400);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
}

// Thousands of sessions: a page costs its rows, and the total is of all of them.
TEST_F(Api, PagesThroughThousandsOfSessions) {
  {
    db::Store s = store();
    db::Transaction transaction(s.database());
    for (int i = 0; i < 3000; ++i)
      s.create_session(
          {.source = "run", .sensor = "BULK-" + std::to_string(i), .tool_version = "t"});
    transaction.commit();
  }
  RunningServer server(options());
  const json page = get(server, "/api/sessions?offset=2900&limit=200");
  EXPECT_EQ(page["total"], 3002);
  ASSERT_EQ(page["sessions"].size(), 102u);
  EXPECT_EQ(page["sessions"][0]["sensor"], "BULK-99");
  EXPECT_EQ(page["sessions"][101]["id"], first_);
  EXPECT_EQ(get(server, "/api/sessions?sensor=BULK-2999")["total"], 1);
  EXPECT_EQ(get(server, "/api/sessions?sensor=BULK-299")["total"], 11);  // a part of the serial
}

}  // namespace
}  // namespace rig::web
