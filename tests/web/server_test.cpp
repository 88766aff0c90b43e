// rig serve's server itself: where it listens, whom it answers, how much it reads and for how
// long, and that it stops when asked (issue 14, "Security").
#include <chrono>

#include "raw_connection.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using testing::RunningServer;
using testing::ServedDatabase;

TEST_F(ServedDatabase, ListensOnLoopbackOnAFreePortByDefault) {
  { db::Store s = store(); }
  RunningServer a(options());
  RunningServer b(options());
  EXPECT_GT(a.port(), 0);
  EXPECT_NE(a.port(), b.port());
  EXPECT_EQ(a.server().bind_address(), "127.0.0.1");
  EXPECT_EQ(a.server().url(), "http://127.0.0.1:" + std::to_string(a.port()));
  const auto res = a.client()->Get("/api/sessions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST_F(ServedDatabase, APortInUseIsABindError) {
  { db::Store s = store(); }
  RunningServer a(options());
  ServeOptions same = options();
  same.port = a.port();
  EXPECT_THROW(Server{same}, BindError);
}

TEST_F(ServedDatabase, StopsWhenAskedEvenBeforeItRuns) {
  { db::Store s = store(); }
  Server server(options());
  server.stop();
  server.run();  // returns at once: the stop was not lost
  SUCCEED();
}

// A page of another site whose name resolves to 127.0.0.1 (DNS rebinding) sends its own
// name as Host: the server does not answer it, reads or writes.
TEST_F(ServedDatabase, AnswersOnlyRequestsThatNameItInTheirHost) {
  { db::Store s = store(); }
  RunningServer server(options());
  auto client = server.client();
  for (const std::string& host : std::vector<std::string>{
           "evil.example:" + std::to_string(server.port()), "127.0.0.1", "127.0.0.1:1"}) {
    const auto res = client->Get("/api/sessions", {{"Host", host}});
    ASSERT_TRUE(res) << host;
    EXPECT_EQ(res->status, 421) << host;
    EXPECT_EQ(res->body.find("sessions\""), std::string::npos);
  }
  const auto local =
      client->Get("/api/sessions", {{"Host", "localhost:" + std::to_string(server.port())}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
}

TEST_F(ServedDatabase, RefusesMethodsItDoesNotServeAndBodiesBeyondItsLimit) {
  { db::Store s = store(); }
  ServeOptions o = options(true);
  o.max_body_bytes = 1024;
  RunningServer server(o);
  auto client = server.client();
  const auto put = client->Put("/api/sessions", "{}", "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 405);
  const std::string big(4096, 'x');
  const auto post = client->Post("/sessions/1/notes", {{"Origin", server.origin()}}, "notes=" + big,
                                 "application/x-www-form-urlencoded");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 413);
}

// A client that connects and sends half a request is dropped after the request's deadline
// instead of holding a thread of the server forever (slowloris).
TEST_F(ServedDatabase, DropsAClientThatStopsSendingAfterTheRequestTimeout) {
  { db::Store s = store(); }
  ServeOptions o = options();
  o.request_timeout = std::chrono::seconds(1);
  RunningServer server(o);
  testing::RawConnection c(server.port());
  ASSERT_TRUE(c.connected());
  ASSERT_TRUE(c.send_text("GET /api/sessions HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  const auto start = std::chrono::steady_clock::now();
  // It may say 400 first; then it closes the connection, and never serves it.
  const auto answer = c.response(std::chrono::seconds(20));
  EXPECT_TRUE(!answer || answer->find("200 OK") == std::string::npos) << answer.value_or("");
  EXPECT_TRUE(c.closed_within(std::chrono::seconds(20))) << "the server kept the slow client";
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(15));
}

}  // namespace
}  // namespace rig::web
