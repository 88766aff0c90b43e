// The writing routes: absent without --allow-edit; with it, POST only, with this server's CSRF
// token and an Origin that is this server; a cross-origin write is refused and changes nothing.
#include <regex>

#include "web_test_util.h"

namespace rig::web {
namespace {

using testing::RunningServer;
using testing::ServedDatabase;

class Editing : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    id_ = testing::import_and_fit(s, "MAG-0001");
    path_ = "/sessions/" + std::to_string(id_);
  }
  // The token of the session page's forms, as a browser would find it.
  std::string token(RunningServer& server) {
    const auto res = server.client()->Get(path_);
    EXPECT_TRUE(res && res->status == 200);
    std::smatch m;
    const std::regex field(R"re(<input type="hidden" name="csrf" value="([0-9a-f]+)">)re");
    if (!res || !std::regex_search(res->body, m, field)) {
      ADD_FAILURE() << "no csrf field on the page";
      return {};
    }
    return m[1];
  }
  // A form post as the session page's form makes it: with the session's UUID, unless given.
  httplib::Result post(RunningServer& server, const std::string& action, httplib::Params form,
                       httplib::Headers headers) {
    if (!form.contains("uuid"))
      form.emplace("uuid", store(app::StoreAccess::kRead).session(id_).uuid);
    return server.client()->Post(path_ + action, headers, form);
  }
  std::vector<std::string> tags() const { return store(app::StoreAccess::kRead).tags(id_); }

  int64_t id_ = 0;
  std::string path_;
};

// Issue 24, finding 7: a form's body may be as large as the documented limit (README: "Bodies
// are limited to 64 KiB"; a note may hold 64 KiB), not httplib's 8 KiB for forms; beyond the
// limit it is 413, form or not.
TEST_F(Editing, ANoteUpToTheBodyLimitSavesFromTheFormAndALargerBodyIs413) {
  RunningServer server(options(true));
  const std::string csrf = token(server);
  const httplib::Headers same{{"Origin", server.origin()}};
  for (const std::size_t size : {9000u, 30000u, 60000u}) {
    std::string note;
    // Characters a form sends as they are, so that the body is the note's size and a little.
    while (note.size() < size) note += "line-" + std::to_string(note.size()) + "-of-the-note.";
    note.resize(size);
    const auto res = post(server, "/notes", {{"csrf", csrf}, {"notes", note}}, same);
    ASSERT_TRUE(res) << size;
    EXPECT_EQ(res->status, 303) << size << ": " << res->body.substr(0, 200);
    const auto saved = store(app::StoreAccess::kRead).session(id_).notes;
    EXPECT_TRUE(saved == note) << size << " bytes posted, " << saved.value_or("").size()
                               << " saved";
  }
  const std::string beyond(70 * 1024, 'x');
  for (const std::string type : {"application/x-www-form-urlencoded", "application/json"}) {
    const auto res =
        server.client()->Post(path_ + "/notes", same, "csrf=" + csrf + "&notes=" + beyond, type);
    ASSERT_TRUE(res) << type;
    EXPECT_EQ(res->status, 413) << type;
  }
}

TEST_F(Editing, AReadOnlyServerHasNoWritingRoutes) {
  RunningServer server(options(false));
  const auto res = post(server, "/tags", {{"add", "golden"}}, {{"Origin", server.origin()}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_TRUE(tags().empty());
}

TEST_F(Editing, TagsNotesAndTheSerialAreWrittenByASameOriginPostWithTheToken) {
  RunningServer server(options(true));
  const std::string csrf = token(server);
  const httplib::Headers same{{"Origin", server.origin()}};
  auto res = post(server, "/tags", {{"csrf", csrf}, {"add", "golden rework"}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 303);
  EXPECT_EQ(res->get_header_value("Location"), path_);
  EXPECT_EQ(tags(), (std::vector<std::string>{"golden", "rework"}));
  res = post(server, "/tags", {{"csrf", csrf}, {"remove", "rework"}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(tags(), std::vector<std::string>{"golden"});

  const std::string xss = "<script>alert('note')</script>";
  res = post(server, "/notes", {{"csrf", csrf}, {"notes", xss}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 303);
  res = post(server, "/sensor", {{"csrf", csrf}, {"sensor", "MAG-0002"}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 303);
  const db::SessionRecord record = store(app::StoreAccess::kRead).session(id_);
  EXPECT_EQ(record.notes, xss);
  EXPECT_EQ(record.sensor, "MAG-0002");
  const auto page = server.client()->Get(path_);
  ASSERT_TRUE(page);
  EXPECT_EQ(page->body.find("<script"), std::string::npos);
  EXPECT_NE(page->body.find("&lt;script&gt;alert(&#39;note&#39;)"), std::string::npos);
}

TEST_F(Editing, AWriteWithoutTheTokenOrFromAnotherOriginIsRefusedAndChangesNothing) {
  RunningServer server(options(true));
  const std::string csrf = token(server);
  const struct {
    const char* what;
    httplib::Params form;
    httplib::Headers headers;
  } refused[] = {
      {"no token", {{"add", "x"}}, {{"Origin", server.origin()}}},
      {"a wrong token",
       {{"csrf", std::string(csrf.size(), '0')}, {"add", "x"}},
       {{"Origin", server.origin()}}},
      {"a short token", {{"csrf", csrf.substr(1)}, {"add", "x"}}, {{"Origin", server.origin()}}},
      {"another site's page", {{"csrf", csrf}, {"add", "x"}}, {{"Origin", "http://evil.example"}}},
      {"another port of this host",
       {{"csrf", csrf}, {"add", "x"}},
       {{"Origin", "http://127.0.0.1:" + std::to_string(server.port() + 1)}}},
      {"no Origin", {{"csrf", csrf}, {"add", "x"}}, {}},
      {"an opaque origin", {{"csrf", csrf}, {"add", "x"}}, {{"Origin", "null"}}},
  };
  for (const auto& r : refused) {
    const auto res = post(server, "/tags", r.form, r.headers);
    ASSERT_TRUE(res) << r.what;
    EXPECT_EQ(res->status, 403) << r.what;
  }
  // A form of another site that names this server in Host but is sent to it by DNS rebinding.
  const auto rebound = post(server, "/tags", {{"csrf", csrf}, {"add", "x"}},
                            {{"Origin", "http://evil.example:" + std::to_string(server.port())},
                             {"Host", "evil.example:" + std::to_string(server.port())}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 421);
  // A GET never writes.
  const auto get = server.client()->Get(path_ + "/tags?add=x&csrf=" + csrf);
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 404);
  EXPECT_TRUE(tags().empty());
  EXPECT_TRUE(store(app::StoreAccess::kRead).events(id_).empty());
}

TEST_F(Editing, ADeletionNeedsItsConfirmationAndThenTakesTheWholeSession) {
  RunningServer server(options(true));
  const std::string csrf = token(server);
  const httplib::Headers same{{"Origin", server.origin()}};
  auto res = post(server, "/delete", {{"csrf", csrf}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_NE(res->body.find("confirmation"), std::string::npos);
  EXPECT_NO_THROW(store(app::StoreAccess::kRead).session(id_));
  res = post(server, "/delete", {{"csrf", csrf}, {"confirm", "yes"}}, same);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 303);
  EXPECT_EQ(res->get_header_value("Location"), "/");
  EXPECT_THROW(store(app::StoreAccess::kRead).session(id_), db::NotFound);
  const auto gone = server.client()->Get(path_);
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404);
}

TEST_F(Editing, ABadTagIsABadRequestAndWritesNothing) {
  RunningServer server(options(true));
  const std::string csrf = token(server);
  const auto res = post(server, "/tags", {{"csrf", csrf}, {"add", "ok " + std::string(70, 'x')}},
                        {{"Origin", server.origin()}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_TRUE(tags().empty());
}

// Issue 24: a form carries the UUID of the session its page showed; a post whose UUID is not
// that of the session at the id (a stale page, after the id's session was deleted, or none) is
// refused, 409, and changes nothing.
TEST_F(Editing, AFormForAnotherSessionThanTheOneAtItsIdIsRefusedAndChangesNothing) {
  RunningServer server(options(true));
  const auto page = server.client()->Get(path_);
  ASSERT_TRUE(page);
  const std::string uuid = store(app::StoreAccess::kRead).session(id_).uuid;
  EXPECT_NE(page->body.find(R"(<input type="hidden" name="uuid" value=")" + uuid + "\">"),
            std::string::npos);
  const std::string csrf = token(server);
  const httplib::Headers same{{"Origin", server.origin()}};
  for (const std::string& other :
       {std::string(), std::string("00000000-0000-4000-8000-000000000000")}) {
    auto res = post(server, "/notes", {{"csrf", csrf}, {"uuid", other}, {"notes", "stale"}}, same);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 409) << "uuid '" << other << "'";
    EXPECT_NE(res->body.find("reload"), std::string::npos) << res->body;
    res = post(server, "/delete", {{"csrf", csrf}, {"uuid", other}, {"confirm", "yes"}}, same);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 409);
  }
  EXPECT_NE(store(app::StoreAccess::kRead).session(id_).notes, std::optional<std::string>("stale"));
  EXPECT_NO_THROW(store(app::StoreAccess::kRead).session(id_));
  EXPECT_EQ(post(server, "/notes", {{"csrf", csrf}, {"notes", "fresh"}}, same)->status, 303);
}

}  // namespace
}  // namespace rig::web
