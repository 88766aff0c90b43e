// The read commands, rig fit and rig serve on the central store answer as on the rig's SQLite.
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <sstream>
#include <thread>

#include "central_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

class CentralReads : public CentralStore {
 protected:
  void SetUp() override {
    demo(local_, 5);
    import_paper(local_, "MAG-READ");
    ASSERT_EQ(rig(local_, {"fit", "2", "--loss", "cauchy"}).status, 0);
    ASSERT_EQ(rig(local_, {"accept", "1", "--fit", "1", "--by", "alice"}).status, 0);
    // The firmware formats take the accepted fit only (issue 23): both sessions have one.
    ASSERT_EQ(rig(local_, {"accept", "2", "--fit", "2", "--by", "bob"}).status, 0);
    ASSERT_EQ(rig(local_, {"tag", "2", "paper", "golden"}).status, 0);
    const json pushed = push(local_);
    ASSERT_EQ(pushed["pushed"].size(), 2u);
    for (const auto& p : pushed["pushed"]) ids_.push_back(p["central_id"].get<int64_t>());
  }
  // The port of `rig serve` on `db`, from its ready line.
  int serve(const std::string& db, const std::string& name, std::unique_ptr<ChildProcess>* child,
            std::vector<std::string> options = {}) {
    std::filesystem::create_directories(dir_ / name);
    std::vector<std::string> argv{kRig, "serve", "--port", "0", "--db", db};
    argv.insert(argv.end(), options.begin(), options.end());
    *child = std::make_unique<ChildProcess>(argv, dir_.path() / name);
    const std::regex ready(R"(listening http://127\.0\.0\.1:(\d+)\n)");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline && (*child)->running()) {
      std::smatch m;
      const std::string out = read_text(dir_ / name / "child.stdout");
      if (std::regex_search(out, m, ready)) return std::stoi(m[1]);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // waiting, not asserting
    }
    ADD_FAILURE() << "no ready line: " << read_text(dir_ / name / "child.stderr");
    return 0;
  }

  std::string local_ = rig_db("rig-a");
  std::vector<int64_t> ids_;  // central ids of local sessions 1 and 2
};

TEST_F(CentralReads, EveryReadCommandGivesTheSameJsonOnBothStores) {
  EXPECT_EQ(without_ids(rig_json(central_, {"sessions"})),
            without_ids(rig_json(local_, {"sessions"})));
  EXPECT_EQ(without_ids(rig_json(central_, {"sessions", "--tag", "golden"})),
            without_ids(rig_json(local_, {"sessions", "--tag", "golden"})));
  EXPECT_EQ(without_ids(rig_json(central_, {"sessions", "--sensor", "READ"})),
            without_ids(rig_json(local_, {"sessions", "--sensor", "READ"})));
  for (int k = 0; k < 2; ++k) {
    const std::string here = std::to_string(k + 1), there = std::to_string(ids_[k]);
    for (std::vector<std::string> command : {std::vector<std::string>{"show"},
                                             {"fits"},
                                             {"report"},
                                             {"show", "--offset", "3", "--limit", "4"}}) {
      std::vector<std::string> a = command, b = command;
      a.insert(a.begin() + 1, here);
      b.insert(b.begin() + 1, there);
      EXPECT_EQ(without_ids(rig_json(central_, b)), without_ids(rig_json(local_, a)))
          << command[0] << " of session " << here;
    }
    for (const char* format : {"csv", "c-header", "json"}) {
      const ProcessResult a = rig(local_, {"export", here, "--format", format});
      const ProcessResult b = rig(central_, {"export", there, "--format", format});
      ASSERT_EQ(a.status, 0) << a.err;
      ASSERT_EQ(b.status, 0) << b.err;
      if (std::string(format) == "json") {
        EXPECT_EQ(without_ids(json::parse(b.out)), without_ids(json::parse(a.out)));
      } else if (std::string(format) == "csv") {
        EXPECT_EQ(b.out, a.out) << format;  // the numbers, digit for digit
      }
    }
  }
  const json shown = rig_json(central_, {"show", std::to_string(ids_[0])});
  EXPECT_EQ(shown["origin"]["id"], 1);
  const std::string uuid = rig_json(local_, {"show", "1"})["uuid"];
  EXPECT_EQ(shown["uuid"], uuid);
  // The UUID names the session in either store.
  EXPECT_EQ(rig_json(central_, {"show", uuid}), shown);
  EXPECT_EQ(without_ids(rig_json(local_, {"report", uuid})),
            without_ids(rig_json(central_, {"report", uuid})));
  EXPECT_EQ(rig(central_, {"show", "no-such-session"}).status, 2);
}

// Every line but the comments (which name each store's session and fit ids) of an export.
std::string values_of(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (!line.starts_with("#")) out += line + "\n";
  return out;
}

// The expanded uncertainties a certificate states, in its order.
std::vector<std::string> uncertainties(const std::string& html) {
  std::vector<std::string> out;
  for (std::size_t at = html.find("\u00b1"); at != std::string::npos;
       at = html.find("\u00b1", at + 1))
    out.push_back(html.substr(at, html.find('<', at) - at));
  return out;
}

TEST_F(CentralReads, AutopilotFilesAndTheCertificateAreTheSameFromTheCentralStore) {
  for (const char* format : {"ardupilot", "px4"}) {
    const ProcessResult a = rig(local_, {"export", "1", "--format", format});
    const ProcessResult b = rig(central_, {"export", std::to_string(ids_[0]), "--format", format});
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(values_of(b.out), values_of(a.out)) << format;
    EXPECT_FALSE(values_of(a.out).empty());
  }
  const std::string here = (dir_ / "local.html").string(), there = (dir_ / "central.html").string();
  const ProcessResult a = rig(local_, {"certificate", "1", "-o", here});
  const ProcessResult b = rig(central_, {"certificate", std::to_string(ids_[0]), "-o", there});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_GT(uncertainties(read_text(here)).size(), 10u);
  EXPECT_EQ(uncertainties(read_text(there)), uncertainties(read_text(here)));
}

TEST_F(CentralReads, AFitMadeCentrallyHasTheNumbersOfTheSameFitOnTheRig) {
  for (int k = 0; k < 2; ++k) {
    const std::string here = std::to_string(k + 1), there = std::to_string(ids_[k]);
    for (std::vector<std::string> options :
         {std::vector<std::string>{}, {"--loss", "huber"}, {"--loss", "cauchy"}}) {
      std::vector<std::string> a{"fit", here}, b{"fit", there};
      a.insert(a.end(), options.begin(), options.end());
      b.insert(b.end(), options.begin(), options.end());
      const json local_fit = rig_json(local_, a);
      const json central_fit = rig_json(central_, b);
      EXPECT_EQ(central_fit["result"]["parameters"], local_fit["result"]["parameters"]);
      EXPECT_EQ(central_fit["result"]["fit_set"], local_fit["result"]["fit_set"]);
      EXPECT_EQ(without_ids(central_fit["result"]["readings"]),
                without_ids(local_fit["result"]["readings"]));
    }
  }
  // The stored central fit reads back as made.
  const json fits = rig_json(central_, {"fits", std::to_string(ids_[1])})["fits"];
  EXPECT_EQ(fits.size(), 4u);  // pushed one, made three
}

TEST_F(CentralReads, RigServeOnTheCentralStoreAnswersAsOnTheRigsFile) {
  std::unique_ptr<ChildProcess> central_server, local_server;
  const int central_port = serve(central_, "serve-central", &central_server);
  const int local_port = serve(local_, "serve-local", &local_server);
  ASSERT_GT(central_port, 0);
  ASSERT_GT(local_port, 0);
  httplib::Client central("127.0.0.1", central_port), local("127.0.0.1", local_port);
  const auto get = [](httplib::Client& client, const std::string& path) {
    const auto res = client.Get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return json();
    EXPECT_EQ(res->status, 200) << path << ": " << res->body;
    return json::parse(res->body);
  };
  EXPECT_EQ(without_ids(get(central, "/api/sessions")), without_ids(get(local, "/api/sessions")));
  for (int k = 0; k < 2; ++k) {
    const std::string here = "/api/sessions/" + std::to_string(k + 1);
    const std::string there = "/api/sessions/" + std::to_string(ids_[k]);
    for (const char* tail : {"", "/steps", "/fits", "/report"})
      EXPECT_EQ(without_ids(get(central, there + tail)), without_ids(get(local, here + tail)))
          << tail;
    const auto page = central.Get("/sessions/" + std::to_string(ids_[k]));
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->body.find(k == 0 ? "simulated" : "MAG-READ"), std::string::npos);
  }
  const auto list = central.Get("/");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  EXPECT_NE(list->body.find("MAG-READ"), std::string::npos);
}

// What a reviewer does on one rig's file, done on the central store: tags, a note and the
// serial from the command line and from `rig serve --allow-edit`, and a deletion. A push
// afterwards keeps the reviewer's edits, and brings a deleted session back (the rig has it).
TEST_F(CentralReads, AReviewerEditsAndDeletesThereAndAPushKeepsTheEdits) {
  const std::string id = std::to_string(ids_[1]);
  ASSERT_EQ(rig(central_, {"tag", id, "reviewed"}).status, 0);
  ASSERT_EQ(rig(central_, {"tag", id, "--remove", "paper"}).status, 0);
  ASSERT_EQ(rig(central_, {"note", id, "checked against the paper"}).status, 0);
  std::unique_ptr<ChildProcess> server;
  const int port = serve(central_, "serve-edit", &server, {"--allow-edit"});
  ASSERT_GT(port, 0);
  httplib::Client client("127.0.0.1", port);
  const auto page = client.Get("/sessions/" + id);
  ASSERT_TRUE(page);
  std::smatch m;
  const std::regex field(R"re(<input type="hidden" name="csrf" value="([0-9a-f]+)">)re");
  ASSERT_TRUE(std::regex_search(page->body, m, field));
  const std::string csrf = m[1].str();
  // The form names the session it was made for (issue 24), as a browser posts it.
  const std::regex of_session(R"re(<input type="hidden" name="uuid" value="([0-9a-f-]+)">)re");
  ASSERT_TRUE(std::regex_search(page->body, m, of_session));
  const httplib::Headers same{{"Origin", "http://127.0.0.1:" + std::to_string(port)}};
  const auto posted =
      client.Post("/sessions/" + id + "/sensor", same,
                  httplib::Params{{"csrf", csrf}, {"uuid", m[1].str()}, {"sensor", "MAG-0099"}});
  ASSERT_TRUE(posted);
  EXPECT_EQ(posted->status, 303) << posted->body;

  json shown = rig_json(central_, {"show", id, "--limit", "0"});
  EXPECT_EQ(shown["tags"], json({"golden", "reviewed"}));
  EXPECT_EQ(shown["notes"], "checked against the paper");
  EXPECT_EQ(shown["sensor"], "MAG-0099");

  ASSERT_EQ(rig(local_, {"tag", "2", "rework"}).status, 0);  // the session grew on the rig
  json pushed = push(local_);
  EXPECT_EQ(pushed["pushed"][1]["outcome"], "updated");
  shown = rig_json(central_, {"show", id, "--limit", "0"});
  // The rig's new tag arrives; "paper", which the rig still has, stays removed.
  EXPECT_EQ(shown["tags"], json({"golden", "reviewed", "rework"}));
  EXPECT_EQ(shown["notes"], "checked against the paper");
  EXPECT_EQ(shown["sensor"], "MAG-0099");

  ASSERT_EQ(rig(central_, {"delete", std::to_string(ids_[0]), "--yes"}).status, 0);
  EXPECT_EQ(rig_json(central_, {"sessions"})["sessions"].size(), 1u);
  pushed = push(local_);
  EXPECT_EQ(pushed["pushed"][0]["outcome"], "added");
  EXPECT_NE(pushed["pushed"][0]["central_id"], ids_[0]);
  EXPECT_EQ(rig_json(central_, {"sessions"})["sessions"].size(), 2u);
}

}  // namespace
}  // namespace rig::testing
