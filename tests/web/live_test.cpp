// A run, live: /api/sessions/ID/live over a run the test writes step by step (the plan, the
// next attitude, the ETA, the wait for the next step), and the live page in headless chromium
// while `rig run` drives `rig sim`: the step count shown advances without a reload.
//
// RIG_SERVE_SCREENSHOTS=DIR keeps the live page's screenshot there (docs/serve-live.png).
#include "rig/app/run/live.h"

#include <signal.h>

#include <chrono>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "chromium.h"
#include "png_pixels.h"
#include "rig/app/common/display_text.h"
#include "rig/app/common/profiles.h"
#include "rig/app/run/run.h"
#include "web_test_util.h"

namespace rig::web {
namespace {

using nlohmann::json;
using testing::RunningServer;
using testing::ServedDatabase;
namespace fs = std::filesystem;

const std::string kQuick6 = std::string(RIG_PROCEDURES_DIR) + "/quick6.toml";

class LiveApi : public ServedDatabase {
 protected:
  void SetUp() override {
    db::Store s = store();
    run_ = app::plan_run(kQuick6, app::load_rig_profile({}));
    id_ = app::create_run_session(s, run_, {"LIVE-1", "", "", kQuick6, "test"});
    s.set_session_status(id_, db::SessionStatus::kRunning);
  }
  // Stores the plan's step `i` as the engine would: completed, timed, with its samples.
  void store_step(int i) {
    db::Store s = store(app::StoreAccess::kWrite);
    const auto& planned = run_.plan.phases[0].steps[static_cast<std::size_t>(i)];
    db::Step step{
        .phase = run_.plan.phases[0].phase.name, .index = i, .label = planned.target.label};
    step.commanded = {planned.commanded.phi_deg, planned.commanded.gamma_deg,
                      planned.commanded.theta_deg};
    step.measured = step.commanded;
    step.status = db::StepStatus::kCompleted;
    step.mean_nT = solver::Vec3(20000 + 100 * i, 5000, 40000);
    step.stddev_nT = solver::Vec3(1, 2, 3);
    step.started = "2026-12-16T10:00:" + std::to_string(10 + 2 * i) + ".000Z";
    step.finished = "2026-12-16T10:00:" + std::to_string(11 + 2 * i) + ".000Z";
    std::vector<db::Sample> samples;
    for (int k = 0; k < 30; ++k)
      samples.push_back({0.1 * k, solver::Vec3(20000 + k, 5000, 40000), {}});
    s.add_step(id_, step, samples);
    s.add_event(id_, "step", "reference " + planned.target.label + " stored");
  }
  json live(RunningServer& server, const std::string& query = {}) {
    const auto res = server.client()->Get("/api/sessions/" + std::to_string(id_) + "/live" + query);
    EXPECT_TRUE(res);
    if (!res) return nullptr;
    EXPECT_EQ(res->status, 200) << res->body;
    return json::parse(res->body);
  }

  app::RunPlan run_;
  int64_t id_ = 0;
};

TEST_F(LiveApi, SaysTheProgressTheNextAttitudeTheLastSamplesAndTheEta) {
  RunningServer server(options());
  json l = live(server);
  EXPECT_TRUE(l["running"]);
  EXPECT_EQ(l["planned_steps"], 6);
  EXPECT_EQ(l["completed_steps"], 0);
  EXPECT_TRUE(l["eta_s"].is_null());  // nothing to scale the plan's estimate by yet
  EXPECT_EQ(l["next"]["label"], run_.plan.phases[0].steps[0].target.label);

  store_step(0);
  store_step(1);
  l = live(server);
  EXPECT_EQ(l["completed_steps"], 2);
  EXPECT_EQ(l["stored_steps"], 2);
  EXPECT_EQ(l["next"]["label"], run_.plan.phases[0].steps[2].target.label);
  const auto& third = run_.plan.phases[0].steps[2].commanded;
  EXPECT_EQ(l["next"]["commanded_deg"],
            json::array({third.phi_deg, third.gamma_deg, third.theta_deg}));
  EXPECT_EQ(l["last_step"]["label"], run_.plan.phases[0].steps[1].target.label);
  EXPECT_EQ(l["last_step"]["stddev_nT"], json::array({1.0, 2.0, 3.0}));
  ASSERT_EQ(l["last_samples"].size(), app::kLiveSamples);  // the last 20 of 30
  EXPECT_DOUBLE_EQ(l["last_samples"][0]["t_s"].get<double>(), 1.0);
  EXPECT_TRUE(l["eta_s"].is_number());
  EXPECT_GE(l["eta_s"].get<double>(), 0.0);
  EXPECT_EQ(l["eta_text"], app::duration_text(l["eta_s"].get<double>()));  // as the console
  EXPECT_EQ(l["events"].back()["message"],
            "reference " + run_.plan.phases[0].steps[1].target.label + " stored");
  EXPECT_NE(l["coverage_svg"].get<std::string>().find("<circle"), std::string::npos);
}

// Issue 26, finding 7: "elapsed 13 s" 1 min 49 s into a run. Elapsed is the wall time since
// the run started (homing and prompts in it), not from the first step's start to the last
// one's end (2 s here).
TEST_F(LiveApi, ElapsedIsTheWallTimeSinceTheRunStarted) {
  {
    db::Store s = store(app::StoreAccess::kWrite);
    // Made 100 s ago, as if homing and a prompt had taken that before the first step.
    s.database().execute(
        "UPDATE sessions SET created = strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '-100 seconds') "
        "WHERE id = " +
        std::to_string(id_));
  }
  store_step(0);
  store_step(1);
  RunningServer server(options());
  const json l = live(server);
  EXPECT_NEAR(l["elapsed_s"].get<double>(), 100.0, 5.0);
  EXPECT_EQ(l["elapsed_text"], app::duration_text(l["elapsed_s"].get<double>()));
}

// Issue 26, finding 5: a heading commanded as -90 (270 the short way) and read back wound up
// (1368), and a tilt of -0.001: the pages show 270.00, 288.00 and 0.00, as the console does.
TEST_F(LiveApi, HeadingsReadInZeroTo360AndNeverAsMinusZero) {
  {
    db::Store s = store(app::StoreAccess::kWrite);
    db::Step step{.phase = "reference", .index = 0, .label = "h"};
    step.commanded = {-90.0, 0.0, 0.0};
    step.measured = solver::Attitude{1368.0, -0.001, 0.0};
    step.status = db::StepStatus::kCompleted;
    step.mean_nT = solver::Vec3(20000, 5000, 40000);
    step.stddev_nT = solver::Vec3(1, 2, 3);
    step.started = "2026-12-16T10:00:10.000Z";
    step.finished = "2026-12-16T10:00:11.000Z";
    const std::vector<db::Sample> samples{{0.0, solver::Vec3(20000, 5000, 40000), {}}};
    s.add_step(id_, step, samples);
  }
  RunningServer server(options());
  EXPECT_EQ(live(server)["last_commanded_text"], "270.00 0.00 0.00");
  const auto page = server.client()->Get("/sessions/" + std::to_string(id_));
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find(">270.00 0.00 0.00<"), std::string::npos) << page->body;
  EXPECT_NE(page->body.find(">288.00 0.00 0.00<"), std::string::npos) << page->body;
  EXPECT_EQ(page->body.find("-0.00"), std::string::npos);
  EXPECT_EQ(page->body.find("-90.00"), std::string::npos);
}

TEST_F(LiveApi, AnswersAWaitingRequestWhenTheNextStepIsStored) {
  RunningServer server(options());
  store_step(0);
  auto waiting =
      std::async(std::launch::async, [&] { return live(server, "?after=1&wait_ms=10000"); });
  // It waits while nothing changes...
  EXPECT_EQ(waiting.wait_for(std::chrono::milliseconds(400)), std::future_status::timeout);
  store_step(1);
  // ...and answers once the step is committed, long before its 10 s.
  ASSERT_EQ(waiting.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  EXPECT_EQ(waiting.get()["completed_steps"], 2);
}

// A page watching a run must not hold a stopping server for its 10 s wait (issue 25).
TEST_F(LiveApi, AWaitingRequestIsAnsweredWhenTheServerStops) {
  auto server = std::make_unique<RunningServer>(options());
  store_step(0);
  auto waiting =
      std::async(std::launch::async, [&] { return live(*server, "?after=1&wait_ms=10000"); });
  EXPECT_EQ(waiting.wait_for(std::chrono::milliseconds(400)), std::future_status::timeout);
  const auto start = std::chrono::steady_clock::now();
  server->server().stop();
  ASSERT_EQ(waiting.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  EXPECT_EQ(waiting.get()["completed_steps"], 1);
  server.reset();  // joins the server's threads
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

TEST_F(LiveApi, DoesNotWaitForARunThatEndedOrWithoutAKnownCount) {
  RunningServer server(options());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(live(server, "?wait_ms=10000")["completed_steps"], 0);  // no `after`: at once
  store(app::StoreAccess::kWrite).set_session_status(id_, db::SessionStatus::kInterrupted, "test");
  EXPECT_FALSE(live(server, "?after=0&wait_ms=10000")["running"]);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  const auto bad =
      server.client()->Get("/api/sessions/" + std::to_string(id_) + "/live?wait_ms=99999");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
}

TEST_F(LiveApi, ThePageEscapesWhatUsersWroteAndLoadsOnlyItsOwnScript) {
  {
    db::Store s = store(app::StoreAccess::kWrite);
    s.set_sensor(id_, "<script>alert(1)</script>", "test");
    s.add_event(id_, "note", "<img src=x onerror=alert(2)>");
  }
  RunningServer server(options());
  const auto page = server.client()->Get("/sessions/" + std::to_string(id_) + "/live");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  EXPECT_EQ(testing::count(page->body, "<script"), 1);
  EXPECT_NE(page->body.find("<script src=\"/assets/live.js\" defer=\"defer\"></script>"),
            std::string::npos);
  EXPECT_EQ(page->body.find("<img"), std::string::npos);
  EXPECT_NE(page->body.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("script-src 'self'"),
            std::string::npos);
  const auto script = server.client()->Get("/assets/live.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(script->body.find("innerHTML"), std::string::npos);  // text only, never markup
}

// ---- The live page while a real run writes ----

// A program of the test, its output in a folder of its own; stopped by pid when it is over.
class Program {
 public:
  Program(const std::vector<std::string>& argv, const fs::path& dir) : dir_(dir) {
    fs::create_directories(dir_);
    child_ = std::make_unique<rig::testing::ChildProcess>(argv, dir_);
  }
  ~Program() {
    if (child_->running()) child_->kill(SIGTERM);
    child_->wait();
  }
  std::string out() const { return rig::testing::read_text(dir_ / "child.stdout"); }
  std::string err() const { return rig::testing::read_text(dir_ / "child.stderr"); }
  rig::testing::ChildProcess& child() { return *child_; }

 private:
  fs::path dir_;
  std::unique_ptr<rig::testing::ChildProcess> child_;
};

// Waits (not asserts) up to `limit` for `ready`; true when it came.
template <typename F>
bool eventually(F ready, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

int attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex(name + "=\"(\\d+)\""))) return -1;
  return std::stoi(m[1]);
}

TEST_F(ServedDatabase, TheLivePageShowsTheStepCountAdvanceWhileRigRunWrites) {
  const auto program = rig::testing::find_chromium();
  if (!program) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const rig::testing::Chromium chromium(*program, dir_.path());

  Program sim({RIG_BINARY, "sim", "--port", "0", "--speed", "10", "--seed", "5"}, dir_ / "sim");
  std::smatch m;
  std::string sim_out;  // m points into it: it outlives the search
  const std::regex ready(R"(listening 127\.0\.0\.1:(\d+)\n)");
  ASSERT_TRUE(eventually([&] { return std::regex_search(sim_out = sim.out(), m, ready); },
                         std::chrono::seconds(20)))
      << sim.err();
  const std::string endpoint = "127.0.0.1:" + m[1].str();
  Program run(
      {RIG_BINARY, "run", std::string(RIG_PROCEDURES_DIR) + "/sphere24.toml", "--endpoint",
       endpoint, "--time-scale", "10", "--yes", "--sensor", "LIVE-7", "--db", db_path().string()},
      dir_ / "run");
  // The page is loaded once the run has stored its first step.
  ASSERT_TRUE(eventually(
      [&] {
        if (!fs::exists(db_path())) return false;
        try {
          return store(app::StoreAccess::kRead).session(1).steps_completed >= 1;
        } catch (const std::exception&) {
          return false;
        }
      },
      std::chrono::seconds(60)))
      << run.err();

  RunningServer server(options());
  // Chromium's virtual time runs the page's timers at once but waits for its requests, which
  // the server answers as the run stores steps: the page polls, in real time, until the budget.
  const std::string dom =
      chromium.dump_dom(server.origin() + "/sessions/1/live", {"--virtual-time-budget=3000"});
  const int initial = attribute(dom, "data-initial-completed");
  const int shown = attribute(dom, "data-completed");
  const int updates = attribute(dom, "data-updates");
  ASSERT_GE(initial, 1) << dom.substr(0, 2000);
  EXPECT_GT(updates, 1);
  EXPECT_GT(shown, initial) << "the page's step count did not advance";
  std::smatch counted;
  ASSERT_TRUE(
      std::regex_search(dom, counted, std::regex(R"re(<strong id="completed">(\d+)</strong>)re")));
  EXPECT_EQ(std::stoi(counted[1]), shown);
  EXPECT_NE(dom.find("<svg"), std::string::npos);
  EXPECT_NE(dom.find("LIVE-7"), std::string::npos);

  const std::string png =
      chromium.screenshot(server.origin() + "/sessions/1/live", dir_ / "live.png", 1400);
  EXPECT_GT(testing::pixel_stats(testing::decode_png(png)).variance, 300.0);
  if (const char* keep = std::getenv("RIG_SERVE_SCREENSHOTS"); keep && *keep)
    rig::testing::write_text(fs::path(keep) / "serve-live.png", png);
  EXPECT_EQ(run.child().wait(), 0) << run.err();
}

// The reference magnetometer's timeline on the live page (issue 28): drawn as the run logs it,
// and redrawn from what the page fetches, so that it grows while the run writes.
TEST_F(ServedDatabase, TheLivePageDrawsTheDriftTimelineAsTheReferenceIsLogged) {
  const auto program = rig::testing::find_chromium();
  if (!program) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const rig::testing::Chromium chromium(*program, dir_.path());
  const fs::path profile = dir_ / "reference-rig.toml";
  rig::testing::write_text(profile, drivers::load_default_profile().text + "\n" +
                                        rig::testing::read_text(fs::path(RIG_TEST_DATA_DIR) /
                                                                "reference-magnetometer.toml"));
  Program sim({RIG_BINARY, "--rig", profile.string(), "sim", "--port", "0", "--speed", "10",
               "--seed", "5", "--drift-walk", "20"},
              dir_ / "sim");
  std::smatch m;
  std::string sim_out;
  const std::regex ready(R"(listening 127\.0\.0\.1:(\d+)\n)");
  ASSERT_TRUE(eventually([&] { return std::regex_search(sim_out = sim.out(), m, ready); },
                         std::chrono::seconds(20)))
      << sim.err();
  Program run(
      {RIG_BINARY, "--rig", profile.string(), "run",
       std::string(RIG_PROCEDURES_DIR) + "/sphere24.toml", "--endpoint", "127.0.0.1:" + m[1].str(),
       "--time-scale", "10", "--yes", "--db", db_path().string()},
      dir_ / "run");
  ASSERT_TRUE(eventually(
      [&] {
        if (!fs::exists(db_path())) return false;
        try {
          return store(app::StoreAccess::kRead).session(1).steps_completed >= 1;
        } catch (const std::exception&) {
          return false;
        }
      },
      std::chrono::seconds(60)))
      << run.err();
  RunningServer server(options());
  const auto first = server.client()->Get("/sessions/1/live");
  ASSERT_TRUE(first);
  const auto drift_figure = [](const std::string& page) {
    const auto at = page.find("<figure id=\"drift\"");
    if (at == std::string::npos) return std::string();
    return page.substr(at, page.find("</figure>", at) - at);
  };
  const auto drift_path = [&](const std::string& page) {
    const std::string figure = drift_figure(page);
    const std::string mark = "class=\"axis-x line\" d=\"";
    const auto d = figure.find(mark);
    if (d == std::string::npos) return std::string();
    return figure.substr(d + mark.size(), figure.find('"', d + mark.size()) - d - mark.size());
  };
  const std::size_t drawn = drift_path(first->body).size();
  EXPECT_GT(drawn, 0u) << "no drift timeline on the page";
  const std::string dom =
      chromium.dump_dom(server.origin() + "/sessions/1/live", {"--virtual-time-budget=3000"});
  EXPECT_GT(attribute(dom, "data-updates"), 1);
  // Drawn again by the page's script from what it fetched, not only as the server first sent it.
  EXPECT_GE(attribute(drift_figure(dom), "data-drawn"), 1) << "the script did not redraw it";
  EXPECT_GE(drift_path(dom).size(), drawn) << "the timeline did not grow";
  EXPECT_EQ(run.child().wait(), 0) << run.err();
}

}  // namespace
}  // namespace rig::web
