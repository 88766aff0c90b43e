// rig serve under heavy requests (issue 25), as a process over a session large enough that its
// page takes seconds of a core: a request whose client hangs up stops computing, requests
// beyond --max-heavy-requests are refused at once while light ones are answered, and SIGTERM
// ends the process quickly with requests in flight.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <sstream>

#include "raw_connection.h"
#include "serve_child.h"

namespace rig::web {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using testing::RawConnection;
using testing::ServedDatabase;

// Readings of one session: at 2x10^5 the session page (linear since issue 25) still takes a
// second or more of a core, enough to see work go on, or not, after a client left; and its
// streamed JSON report (about 70 MB) is far more than the sockets' buffers hold, so that a
// client that reads none of it keeps the stream, and its place under the cap, as long as it is
// connected.
constexpr int kReadings = 200000;

// The readings on a golden-angle spiral of directions (well spread for the affine fit), the
// carrier's field a fixed affine map of the reference with a deterministic ripple.
void write_large_csv(const std::filesystem::path& file) {
  std::ofstream out(file);
  out << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
  for (int i = 0; i < kReadings; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kReadings, r = std::sqrt(1.0 - z * z);
    const double a = i * 2.399963229728653;
    const double x = 48000 * r * std::cos(a), y = 48000 * r * std::sin(a), f = 48000 * z;
    const double ripple = 5.0 * std::sin(i * 0.7);
    out << "r" << i << "," << (i % 5 == 0 ? "test" : "fit") << "," << std::fmod(a * 57.3, 360.0)
        << "," << 0 << "," << 0 << "," << x << "," << y << "," << f << ","
        << 1.01 * x + 0.002 * y + 120 + ripple << "," << 0.99 * y - 0.003 * f - 340 + ripple << ","
        << 1.02 * f + 0.001 * x + 75 - ripple << "\n";
  }
}

// The CPU time (user + system) the process `pid` has used so far.
std::chrono::duration<double> cpu_time(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  long long utime = 0, stime = 0;
  for (int n = 3; n <= 15 && fields >> field; ++n) {  // fields 14 and 15 of proc(5)
    if (n == 14) utime = std::stoll(field);
    if (n == 15) stime = std::stoll(field);
  }
  return std::chrono::duration<double>(static_cast<double>(utime + stime) /
                                       static_cast<double>(sysconf(_SC_CLK_TCK)));
}

class HeavyRequests : public testing::ServedDatabase {
 protected:
  void SetUp() override {
    const auto csv = dir_ / "large.csv";
    write_large_csv(csv);
    db::Store s = store();
    const int64_t id =
        db::import_readings(s, csv.string(), db::parse_reading_csv(csv.string()), {}).session_id;
    // Stored as a fit of before schema v13 was, without its summary (fit_and_store makes one,
    // and the page then reads no readings): the page visits the readings, the heavy work whose
    // stop these tests measure.
    const app::SessionFit made = app::fit_session(s, id, app::fit_request({}, s.session(id)));
    s.add_fit(id, made.options, made.result, {}, made.pairs);
  }
  void start(const std::vector<std::string>& extra) {
    serve_ = std::make_unique<testing::ServeChild>(db_path(), dir_ / "serve", extra);
    ASSERT_GT(serve_->port(), 0);
  }
  int port() const { return serve_->port(); }
  int pid() { return serve_->process().pid(); }
  // The session page with its report: seconds of a core on today's page at kReadings.
  std::unique_ptr<RawConnection> open_heavy() {
    auto c = std::make_unique<RawConnection>(port());
    EXPECT_TRUE(c->connected() && c->send_get("/sessions/1", port()));
    return c;
  }
  // What the whole page costs the server, read to its end by a client that stays.
  std::chrono::duration<double> page_cost() {
    const auto before = cpu_time(pid());
    RawConnection c(port());
    EXPECT_TRUE(c.send_get("/sessions/1", port()));
    EXPECT_TRUE(c.response(std::chrono::seconds(60)));
    return cpu_time(pid()) - before;
  }
  // Until the server has used `busy` of CPU since `from` (its heavy work started), at most 10 s.
  void wait_until_busy(std::chrono::duration<double> from, std::chrono::duration<double> busy) {
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (cpu_time(pid()) - from < busy && Clock::now() < until)
      std::this_thread::sleep_for(milliseconds(20));  // waiting, not asserting
  }

  // Until the server is idle again (its work stopped or finished), at most 20 s.
  void wait_until_idle() {
    auto last = cpu_time(pid());
    for (const auto until = Clock::now() + std::chrono::seconds(20); Clock::now() < until;) {
      std::this_thread::sleep_for(milliseconds(250));  // waiting, not asserting
      const auto now = cpu_time(pid());
      if (now - last < std::chrono::milliseconds(10)) break;
      last = now;
    }
  }

  std::unique_ptr<testing::ServeChild> serve_;
};

TEST_F(HeavyRequests, AClientThatHangsUpStopsTheServersWork) {
  start({});
  const auto full = page_cost();
  // The same page, its client gone once the server has spent a third of that on it: in the
  // reads from the store (the steps, then the fit's readings), which look at the stop token
  // between blocks of them, as the sections do.
  const auto idle = cpu_time(pid());
  auto client = open_heavy();
  wait_until_busy(idle, full / 3);
  const auto at_hang_up = cpu_time(pid());
  client.reset();  // the reviewer closed the tab
  wait_until_idle();
  const auto after = cpu_time(pid()) - at_hang_up;
  // Without the stop, the rest of the page: two thirds of it; with it, the work to the next
  // check, a block of readings or steps wherever it falls, and the watcher's look at the
  // connection (a quarter of the page is generous for both, under AddressSanitizer too).
  EXPECT_LT(after.count(), 0.25 * full.count())
      << "CPU seconds after the client left: " << after.count() << " (whole page " << full.count()
      << ", hung up at " << (at_hang_up - idle).count() << ")";
  // And the server still answers.
  httplib::Client answer("127.0.0.1", port());
  answer.set_read_timeout(10);
  const auto res = answer.Get("/api/sessions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

// The API's report is streamed: a client that hangs up part-way makes the server's next write
// fail, and its connection watcher cancels the request; either must stop the report's writer
// rather than let it compute the rest into a closed socket (with both ignored, about half of the
// whole report's CPU was spent after the hang-up: 0.13 s of 0.39).
TEST_F(HeavyRequests, AClientThatHangsUpStopsTheStreamedReport) {
  start({});
  const char* path = "/api/sessions/1/report";
  const auto before_whole = cpu_time(pid());
  httplib::Client whole("127.0.0.1", port());
  whole.set_read_timeout(60);
  const auto res = whole.Get(path);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const auto full = cpu_time(pid()) - before_whole;
  // The same report read for a third of its cost, then the client gone.
  const auto idle = cpu_time(pid());
  auto client = std::make_unique<RawConnection>(port());
  ASSERT_TRUE(client->connected() && client->send_get(path, port()));
  for (const auto until = Clock::now() + std::chrono::seconds(20);
       cpu_time(pid()) - idle < full / 3 && Clock::now() < until;)
    ASSERT_FALSE(client->closed_within(milliseconds(20))) << "the report ended before a third";
  const auto at_hang_up = cpu_time(pid());
  client.reset();
  wait_until_idle();
  const auto after = cpu_time(pid()) - at_hang_up;
  EXPECT_LT(after.count(), 0.25 * full.count())
      << "CPU seconds after the client left: " << after.count() << " (whole report " << full.count()
      << ", hung up at " << (at_hang_up - idle).count() << ")";
}

TEST_F(HeavyRequests, BeyondTheCapAHeavyRequestIsRefusedAndALightOneIsAnswered) {
  start({"--max-heavy-requests", "1"});
  // The report streamed to a client that reads none of it: its place is held while the server
  // reads the session and then while its writes wait (up to the server's write timeout, 5 s).
  // A place is taken as the request arrives; a moment lets it arrive first.
  RawConnection first(port());
  ASSERT_TRUE(first.send_get("/api/sessions/1/report", port()));
  std::this_thread::sleep_for(milliseconds(300));  // waiting, not asserting
  RawConnection second(port());
  ASSERT_TRUE(second.send_get("/api/sessions/1/report", port()));
  const auto refused = second.response(std::chrono::seconds(30));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->rfind("HTTP/1.1 503", 0), 0u) << refused->substr(0, 300);
  EXPECT_NE(refused->find("Retry-After: "), std::string::npos) << refused->substr(0, 300);
  EXPECT_NE(refused->find("--max-heavy-requests"), std::string::npos) << refused->substr(0, 300);
  for (const char* light : {"/api/sessions", "/", "/assets/live.js"}) {
    RawConnection c(port());
    ASSERT_TRUE(c.send_get(light, port()));
    const auto answer = c.response(std::chrono::seconds(10));
    ASSERT_TRUE(answer) << light;
    EXPECT_EQ(answer->rfind("HTTP/1.1 200", 0), 0u) << light << ": " << answer->substr(0, 200);
  }
}

TEST_F(HeavyRequests, SigtermEndsTheServerWithinASecondOrTwoWithHeavyRequestsInFlight) {
  start({"--max-heavy-requests", "2"});
  // Both pages a quarter through: three quarters of each still to do when the signal comes
  // (the page takes a fraction of a second of a core since its reads were made block-wise).
  const auto full = page_cost();
  const auto idle = cpu_time(pid());
  auto a = open_heavy();
  auto b = open_heavy();
  wait_until_busy(idle, full / 2);
  const auto sent = Clock::now();
  serve_->process().kill(SIGTERM);
  while (serve_->process().running() && Clock::now() - sent < std::chrono::seconds(30))
    std::this_thread::sleep_for(milliseconds(10));  // waiting; the bound is asserted below
  const auto took = std::chrono::duration<double>(Clock::now() - sent);
  EXPECT_LT(took.count(), 2.0) << "seconds from SIGTERM to the process's end";
  EXPECT_EQ(serve_->process().wait(), 0) << serve_->err();
  // Ended by its work stopping, not by the grace after which the process leaves it behind.
  EXPECT_NE(serve_->err().find("rig serve: stopped\n"), std::string::npos) << serve_->err();
  // Each client was told, rather than left with a connection closed mid-way.
  for (auto* c : {a.get(), b.get()}) {
    const auto answer = c->response(std::chrono::seconds(1));
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->rfind("HTTP/1.1 503", 0), 0u) << answer->substr(0, 200);
  }
}

// A small session's report takes milliseconds: reviewers beyond the cap wait their turn for
// a moment rather than being refused.
TEST_F(ServedDatabase, HeavyRequestsBeyondTheCapWaitAMomentForAPlace) {
  db::Store s = store();
  const int64_t id = testing::import_and_fit(s, "MAG-0001");
  ServeOptions o = options();
  o.max_heavy_requests = 1;
  testing::RunningServer server(o);
  std::vector<std::future<int>> statuses;
  for (int i = 0; i < 8; ++i)
    statuses.push_back(std::async(std::launch::async, [&server, id] {
      const auto res = server.client()->Get("/api/sessions/" + std::to_string(id) + "/report");
      return res ? res->status : 0;
    }));
  for (auto& status : statuses) EXPECT_EQ(status.get(), 200);
}

}  // namespace
}  // namespace rig::web
