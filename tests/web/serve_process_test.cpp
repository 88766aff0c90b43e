// `rig serve` as a process, as a lab runs it: it prints its ready line, answers on
// 127.0.0.1, warns when bound elsewhere, and SIGINT or SIGTERM (sent by pid) stops it cleanly.
#include <signal.h>

#include <chrono>

#include "raw_connection.h"
#include "serve_child.h"

namespace rig::web {
namespace {

using testing::ServedDatabase;

class ServeProcess : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    testing::import_and_fit(s, "MAG-0001");
  }
  // Starts rig serve with `extra`; the port of its ready line (0 when none came in 20 s).
  int start(std::vector<std::string> extra) {
    serve_ = std::make_unique<testing::ServeChild>(db_path(), dir_ / "serve", extra);
    child_ = &serve_->process();
    host_ = serve_->host();
    return serve_->port();
  }
  std::string err() const { return serve_->err(); }

  std::unique_ptr<testing::ServeChild> serve_;
  rig::testing::ChildProcess* child_ = nullptr;
  std::string host_;
};

TEST_F(ServeProcess, PrintsItsAddressServesAndStopsOnSigterm) {
  const int port = start({});
  ASSERT_GT(port, 0);
  EXPECT_EQ(host_, "127.0.0.1");
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(20);
  const auto res = client.Get("/api/sessions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->body.find("MAG-0001"), std::string::npos);
  child_->kill(SIGTERM);
  EXPECT_EQ(child_->wait(), 0);
  EXPECT_NE(err().find("rig serve: stopped"), std::string::npos) << err();
  EXPECT_EQ(err().find("WARNING"), std::string::npos);
}

TEST_F(ServeProcess, StopsOnSigint) {
  ASSERT_GT(start({}), 0);
  child_->kill(SIGINT);
  EXPECT_EQ(child_->wait(), 0);
}

// 127.0.0.2 stands for "another address" without opening the test's database to the network.
TEST_F(ServeProcess, WarnsWhenItListensOnAnotherAddress) {
  const int port = start({"--bind", "127.0.0.2", "--allow-edit"});
  ASSERT_GT(port, 0);
  EXPECT_EQ(host_, "127.0.0.2");
  EXPECT_NE(err().find("WARNING: listening on 127.0.0.2, not on 127.0.0.1"), std::string::npos)
      << err();
  EXPECT_NE(err().find("change or delete"), std::string::npos) << err();
  child_->kill(SIGTERM);
  EXPECT_EQ(child_->wait(), 0);
}

// The connection limits of rig::web are options of rig serve (issue 24): one connection per
// client address here, so a second one at once is answered 503; a limit of 0 is a user error.
TEST_F(ServeProcess, TheConnectionLimitsAreItsOptions) {
  const int port = start({"--max-connections-per-client", "1", "--keep-alive-timeout", "30",
                          "--request-timeout", "5", "--keep-alive-requests", "10"});
  ASSERT_GT(port, 0);
  testing::RawConnection first(port);
  ASSERT_TRUE(first.send_get("/api/sessions", port));
  const auto answered = first.response(std::chrono::seconds(10));
  ASSERT_TRUE(answered);
  EXPECT_EQ(answered->rfind("HTTP/1.1 200", 0), 0u) << *answered;
  EXPECT_NE(answered->find("Keep-Alive: timeout=30, max=10"), std::string::npos) << *answered;
  testing::RawConnection second(port);
  ASSERT_TRUE(second.send_get("/api/sessions", port));
  const auto refused = second.response(std::chrono::seconds(10));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->rfind("HTTP/1.1 503", 0), 0u) << *refused;
  child_->kill(SIGTERM);
  EXPECT_EQ(child_->wait(), 0);
  for (const std::string option : {"--max-connections", "--request-timeout"}) {
    const auto r = rig::testing::run_process(
        {RIG_BINARY, "serve", "--port", "0", "--db", db_path().string(), option, "0"});
    EXPECT_EQ(r.status, 2) << option;
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
  }
}

TEST_F(ServeProcess, RefusesADatabaseThatIsNotThere) {
  const auto r = rig::testing::run_process(
      {RIG_BINARY, "serve", "--port", "0", "--db", (dir_ / "missing.db").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.db"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rig::web
