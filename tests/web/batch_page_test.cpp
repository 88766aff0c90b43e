// A batch's page and API (issue 29): /batches/ID renders app::batch_view's rows, escaped, and
// /api/batches/ID is app::batch_json.
#include <nlohmann/json.hpp>

#include "rig/app/review/batch.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using nlohmann::json;
using testing::RunningServer;
using testing::ServedDatabase;

class BatchPage : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    const int64_t a = testing::import_and_fit(s, "MAG-0001");
    const int64_t b = testing::import_and_fit(s, "<b>FLUX-9</b>");
    const std::vector<db::BatchMember> members{{"slot1", a}, {"slot2", b}};
    batch_ = s.create_batch(members, "rig-a");
  }
  int64_t batch_ = 0;
};

TEST_F(BatchPage, OneRowPerSensorLinkedToItsSessionAndTheSameModelAsJson) {
  RunningServer server(options());
  const std::string id = std::to_string(batch_);
  const auto page = server.client()->Get("/batches/" + id);
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200) << page->body;
  EXPECT_NE(page->body.find("<h1>Batch " + id + "</h1>"), std::string::npos);
  EXPECT_EQ(testing::count(page->body, "data-session="), 2);
  EXPECT_NE(page->body.find("href=\"/sessions/2\""), std::string::npos);
  EXPECT_NE(page->body.find("&lt;b&gt;FLUX-9&lt;/b&gt;"), std::string::npos);
  EXPECT_EQ(page->body.find("<b>FLUX-9</b>"), std::string::npos);

  const auto api = server.client()->Get("/api/batches/" + id);
  ASSERT_TRUE(api);
  ASSERT_EQ(api->status, 200);
  const db::Store s = store();
  EXPECT_EQ(json::parse(api->body), app::batch_json(app::batch_view(s, batch_)));
  const auto missing = server.client()->Get("/api/batches/99");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(BatchPage, AMembersSessionPageLinksToItsBatchAndASessionAloneHasNoLink) {
  RunningServer server(options());
  const std::string id = std::to_string(batch_);
  const auto member = server.client()->Get("/sessions/2");
  ASSERT_TRUE(member);
  ASSERT_EQ(member->status, 200) << member->body;
  EXPECT_NE(member->body.find("<dd id=\"batch\"><a href=\"/batches/" + id + "\">batch " + id +
                              "</a>, slot slot2</dd>"),
            std::string::npos)
      << member->body;
  db::Store s = store();
  const int64_t alone = testing::import_and_fit(s, "MAG-0003");
  const auto page = server.client()->Get("/sessions/" + std::to_string(alone));
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  EXPECT_EQ(page->body.find("/batches/"), std::string::npos);
}

}  // namespace
}  // namespace rig::web
