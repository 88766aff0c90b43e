// Issue 24, finding 2: rig serve cannot be starved. Slow clients are dropped at a deadline for
// their whole request and hold no one else up; idle connections are closed after the
// keep-alive limits and hold no one else up; beyond the connection caps the answer is 503.
// The bounds asserted are generous (seconds where the server takes milliseconds); before the
// fix each of these waited for the attackers to give up.
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "raw_connection.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::RawConnection;
using testing::RunningServer;
using testing::ServedDatabase;

class Connections : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    testing::import_and_fit(s, "MAG-0001");
  }
  // `n` connections to the server from `from`, each connected (or the test fails).
  static std::vector<std::unique_ptr<RawConnection>> connect(const RunningServer& server, int n,
                                                             const std::string& from) {
    std::vector<std::unique_ptr<RawConnection>> out;
    for (int i = 0; i < n; ++i) {
      out.push_back(std::make_unique<RawConnection>(server.port(), from));
      EXPECT_TRUE(out.back()->connected()) << i;
    }
    return out;
  }
  // How long a GET of the session list on a new connection takes; fails beyond 60 s.
  static std::future<milliseconds> timed_get(const RunningServer& server) {
    return std::async(std::launch::async, [&server] {
      const auto start = std::chrono::steady_clock::now();
      auto client = server.client();
      client->set_read_timeout(60);
      const auto res = client->Get("/api/sessions");
      EXPECT_TRUE(res && res->status == 200);
      return std::chrono::duration_cast<milliseconds>(std::chrono::steady_clock::now() - start);
    });
  }
};

// More slow clients than cpp-httplib has threads (8), each sending its header a byte every
// 0.3 s, for as long as the server keeps it: each is dropped at its 2 s deadline, and a GET
// meanwhile is answered at once.
TEST_F(Connections, SlowClientsAreDroppedAtTheirRequestDeadlineAndHoldNoOneUp) {
  ServeOptions o = options();
  o.request_timeout = seconds(2);
  RunningServer server(o);
  auto slow = connect(server, 12, "127.0.0.2");
  const std::string header = "GET /api/sessions HTTP/1.1\r\n" + std::string(1000, 'X');
  std::future<milliseconds> get;
  const auto start = std::chrono::steady_clock::now();
  std::size_t sent = 0;
  std::size_t open = slow.size();
  while (open > 0 && std::chrono::steady_clock::now() - start < seconds(12)) {
    open = 0;
    for (auto& c : slow)
      if (!c->closed_now()) {
        ++open;
        c->send_text(header.substr(sent % header.size(), 1));
      }
    ++sent;
    if (sent == 2) get = timed_get(server);
    std::this_thread::sleep_for(milliseconds(300));  // the slow client's pace, not a wait
  }
  EXPECT_EQ(open, 0u) << "slow clients still held after 12 s, with a deadline of 2 s";
  slow.clear();
  ASSERT_TRUE(get.valid());
  EXPECT_LT(get.get(), seconds(5)) << "a GET waited for the slow clients";
}

// Idle connections (connected, sending nothing) beyond cpp-httplib's 8 threads, with a long
// keep-alive limit: a GET is answered at once, not after the idle ones time out.
TEST_F(Connections, IdleConnectionsHoldNoOneUp) {
  ServeOptions o = options();
  o.keep_alive_timeout = seconds(30);
  RunningServer server(o);
  const auto idle = connect(server, 20, "127.0.0.2");
  std::this_thread::sleep_for(milliseconds(200));  // let the server take them in
  EXPECT_LT(timed_get(server).get(), seconds(5)) << "a GET waited for idle connections";
}

// A keep-alive connection serves at most keep_alive_requests, the last with
// "Connection: close", and one left idle is closed after keep_alive_timeout.
TEST_F(Connections, AKeepAliveConnectionEndsAfterItsRequestsAndWhenIdle) {
  ServeOptions o = options();
  o.keep_alive_requests = 3;
  o.keep_alive_timeout = seconds(1);
  RunningServer server(o);
  RawConnection busy(server.port());
  for (int i = 1; i <= 3; ++i) {
    ASSERT_TRUE(busy.send_get("/api/sessions", server.port()));
    const auto res = busy.response(seconds(10));
    ASSERT_TRUE(res) << "request " << i;
    EXPECT_EQ(res->rfind("HTTP/1.1 200", 0), 0u) << *res;
    EXPECT_EQ(res->find("Connection: close") != std::string::npos, i == 3) << i << ": " << *res;
  }
  EXPECT_TRUE(busy.closed_within(seconds(10)));

  RawConnection idle(server.port());
  ASSERT_TRUE(idle.send_get("/api/sessions", server.port()));
  ASSERT_TRUE(idle.response(seconds(10)));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(idle.closed_within(seconds(20)));
  EXPECT_LT(std::chrono::steady_clock::now() - start, seconds(4));
}

// Beyond max_connections_per_client from one address, or max_connections in all, a request is
// answered 503: JSON under /api/, a short page elsewhere. A place freed is taken again.
TEST_F(Connections, BeyondTheConnectionCapsTheAnswerIs503) {
  ServeOptions o = options();
  o.max_connections_per_client = 2;
  o.max_connections = 3;
  o.keep_alive_timeout = seconds(30);
  RunningServer server(o);
  const int port = server.port();
  // Connections that have been answered once are surely admitted, and stay open.
  const auto held = [port](const std::string& from) {
    auto c = std::make_unique<RawConnection>(port, from);
    EXPECT_TRUE(c->send_get("/api/sessions", port));
    const auto res = c->response(seconds(10));
    EXPECT_TRUE(res && res->rfind("HTTP/1.1 200", 0) == 0) << from << ": " << res.value_or("");
    return c;
  };
  const auto refused = [port](const std::string& from, const std::string& path) {
    RawConnection c(port, from);
    EXPECT_TRUE(c.send_get(path, port));
    return c.response(seconds(10)).value_or("no answer");
  };
  std::vector<std::unique_ptr<RawConnection>> open;
  open.push_back(held("127.0.0.1"));
  open.push_back(held("127.0.0.1"));
  const std::string api = refused("127.0.0.1", "/api/sessions");
  EXPECT_EQ(api.rfind("HTTP/1.1 503", 0), 0u) << api;
  EXPECT_NE(api.find("Content-Type: application/json"), std::string::npos) << api;
  const auto body = nlohmann::json::parse(api.substr(api.find("\r\n\r\n") + 4), nullptr, false);
  EXPECT_EQ(body.value("status", 0), 503) << api;
  EXPECT_TRUE(body.contains("error")) << api;
  const std::string page = refused("127.0.0.1", "/");
  EXPECT_EQ(page.rfind("HTTP/1.1 503", 0), 0u) << page;
  EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos) << page;

  open.push_back(held("127.0.0.2"));  // another client: the third place in all
  const std::string full = refused("127.0.0.3", "/api/sessions");
  EXPECT_EQ(full.rfind("HTTP/1.1 503", 0), 0u) << full;

  open.front().reset();  // a place is freed once the server sees the connection closed
  const auto start = std::chrono::steady_clock::now();
  std::string again;
  do {
    again = refused("127.0.0.3", "/api/sessions");
  } while (again.rfind("HTTP/1.1 503", 0) == 0 &&
           std::chrono::steady_clock::now() - start < seconds(10));
  EXPECT_EQ(again.rfind("HTTP/1.1 200", 0), 0u) << again;
}

}  // namespace
}  // namespace rig::web
