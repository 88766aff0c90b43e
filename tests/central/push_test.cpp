// rig push: two rigs at once, a second push, a session that grew, a push killed midway.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "central_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

std::set<std::string> uuids(const json& sessions) {
  std::set<std::string> out;
  for (const auto& s : sessions["sessions"]) out.insert(s["uuid"].get<std::string>());
  return out;
}

// Every fit of the local session has its twin centrally, with the same numbers to the bit.
void expect_same_fits(const CentralStore& t, const std::string& local, int64_t local_id,
                      int64_t central_id, const std::string& central) {
  const json here = t.rig_json(local, {"fits", std::to_string(local_id)});
  const json there = t.rig_json(central, {"fits", std::to_string(central_id)});
  EXPECT_EQ(without_ids(here), without_ids(there)) << "session " << local_id;
  for (std::size_t k = 0; k < here["fits"].size() && k < there["fits"].size(); ++k) {
    const json a = t.rig_json(
        local, {"export", std::to_string(local_id), "--fit",
                std::to_string(here["fits"][k]["id"].get<int64_t>()), "--format", "json"});
    const json b = t.rig_json(
        central, {"export", std::to_string(central_id), "--fit",
                  std::to_string(there["fits"][k]["id"].get<int64_t>()), "--format", "json"});
    EXPECT_EQ(a["correction"], b["correction"]);
    EXPECT_EQ(a["model"], b["model"]);
    EXPECT_EQ(a["readings"], b["readings"]);
  }
}

TEST_F(CentralStore, TwoRigsPushAtOnceAndEveryFitMatchesItsOriginal) {
  const std::string a = rig_db("rig-a"), b = rig_db("rig-b");
  demo(a, 1);
  import_paper(a, "MAG-A");
  demo(b, 2);
  ASSERT_EQ(rig(b, {"fit", "1", "--loss", "huber"}).status, 0);

  std::filesystem::create_directories(dir_ / "push-a");
  std::filesystem::create_directories(dir_ / "push-b");
  ChildProcess push_a({kRig, "--db", a, "push", "--to", central_}, dir_.path() / "push-a");
  ChildProcess push_b({kRig, "--db", b, "push", "--to", central_}, dir_.path() / "push-b");
  ASSERT_EQ(push_a.wait(), 0) << read_text(dir_ / "push-a" / "child.stderr");
  ASSERT_EQ(push_b.wait(), 0) << read_text(dir_ / "push-b" / "child.stderr");

  const json central = rig_json(central_, {"sessions"});
  ASSERT_EQ(central["sessions"].size(), 3u);
  std::set<std::string> local = uuids(rig_json(a, {"sessions"}));
  for (const auto& u : uuids(rig_json(b, {"sessions"}))) local.insert(u);
  EXPECT_EQ(uuids(central), local);

  for (const std::string& db : {a, b}) {
    const json listed = rig_json(db, {"sessions"});  // outlives the loop
    for (const auto& s : listed["sessions"]) {
      const int64_t id = central_id(s["uuid"]);
      const json there = rig_json(central_, {"show", std::to_string(id)});
      EXPECT_EQ(there["steps"].size(), s["steps"].get<std::size_t>());
      EXPECT_EQ(there["readings"], s["readings"]);
      EXPECT_EQ(there["origin"]["database"], std::filesystem::weakly_canonical(db).string());
      EXPECT_EQ(there["origin"]["id"], s["id"]);
      expect_same_fits(*this, db, s["id"].get<int64_t>(), id, central_);
    }
  }
}

TEST_F(CentralStore, ASecondPushIsANoOpAndASessionThatGrewIsUpdated) {
  const std::string a = rig_db("rig-a");
  demo(a, 3);
  json first = push(a);
  ASSERT_EQ(first["pushed"].size(), 1u);
  EXPECT_EQ(first["pushed"][0]["outcome"], "added");
  const int64_t id = first["pushed"][0]["central_id"].get<int64_t>();

  json again = push(a);
  EXPECT_EQ(again["pushed"][0]["outcome"], "unchanged");
  EXPECT_EQ(again["pushed"][0]["central_id"], id);
  EXPECT_EQ(again["pushed"][0]["rows"], 0);

  // The rig refits and accepts; a reviewer tagged and noted the session centrally meanwhile.
  ASSERT_EQ(rig(a, {"fit", "1", "--loss", "huber"}).status, 0);
  const int64_t new_fit = rig_json(a, {"fits", "1"})["fits"].back()["id"].get<int64_t>();
  ASSERT_EQ(rig(a, {"accept", "1", "--fit", std::to_string(new_fit), "--by", "rig-op"}).status, 0);
  ASSERT_EQ(rig(central_, {"tag", std::to_string(id), "golden"}).status, 0);
  ASSERT_EQ(rig(central_, {"note", std::to_string(id), "reviewed centrally"}).status, 0);

  json grown = push(a);
  EXPECT_EQ(grown["pushed"][0]["outcome"], "updated");
  EXPECT_EQ(grown["pushed"][0]["central_id"], id);
  const json fits = rig_json(central_, {"fits", std::to_string(id)})["fits"];
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[1]["status"], "accepted");
  EXPECT_EQ(fits[1]["accepted_by"], "rig-op");
  const json session = rig_json(central_, {"show", std::to_string(id)});
  EXPECT_EQ(session["tags"], json::array({"golden"}));
  EXPECT_EQ(session["notes"], "reviewed centrally");  // the reviewer's, not the rig's
  EXPECT_EQ(session["steps"].size(), 26u);            // no step twice
  expect_same_fits(*this, a, 1, id, central_);
  EXPECT_EQ(push(a)["pushed"][0]["outcome"], "unchanged");
}

// 2 x 10^5 readings: a push long enough to be killed in the middle of its transaction.
void write_big_csv(const std::filesystem::path& file, int n) {
  std::ofstream out(file);
  out.precision(10);
  out << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
  for (int i = 0; i < n; ++i) {
    // References over the sphere; the sensor scales, skews and offsets them.
    const double a = 0.001 * i,
                 b = std::asin(2.0 * ((i * 0.618034) - std::floor(i * 0.618034)) - 1);
    const double x = 50000 * std::cos(a) * std::cos(b), y = 50000 * std::sin(a) * std::cos(b),
                 z = 50000 * std::sin(b);
    out << 'r' << i << ',' << (i % 5 ? "fit" : "test") << ',' << (i % 360) << ",0,0," << x << ','
        << y << ',' << z << ',' << 1.01 * x + 0.002 * y + 500 << ',' << 0.99 * y - 0.003 * z - 300
        << ',' << 1.005 * z + 0.001 * x + 200 << '\n';
  }
}

TEST_F(CentralStore, APushKilledMidwayLeavesTheCentralStoreAsBeforeAndAPushAgainCompletesIt) {
  const std::string a = rig_db("rig-a");
  demo(a, 4);
  ASSERT_EQ(push(a)["pushed"][0]["outcome"], "added");
  write_big_csv(dir_ / "big.csv", 200000);
  ASSERT_EQ(rig(a, {"import", (dir_ / "big.csv").string(), "--sensor", "BIG"}).status, 0);
  const json before = rig_json(central_, {"sessions"});

  std::filesystem::create_directories(dir_ / "push");
  ChildProcess pushing({kRig, "--db", a, "push", "--to", central_}, dir_.path() / "push");
  // Killed once its transaction is open on the server, before it commits.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool in_transaction = false;
  while (!in_transaction && pushing.running() && std::chrono::steady_clock::now() < deadline) {
    in_transaction = cluster_.query("central",
                                    "SELECT count(*) FROM pg_stat_activity WHERE application_name "
                                    "= 'rig push' AND xact_start IS NOT NULL") != "0";
  }
  ASSERT_TRUE(in_transaction) << "the push ended before it could be killed: "
                              << read_text(dir_ / "push" / "child.stderr");
  pushing.kill(SIGKILL);
  EXPECT_EQ(pushing.wait(), 128 + SIGKILL);
  // The server rolls back the dead client's transaction: nothing of the big session is there.
  for (int i = 0; i < 100 && cluster_.query("central",
                                            "SELECT count(*) FROM pg_stat_activity WHERE "
                                            "application_name = 'rig push'") != "0";
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // waiting for the backend to go
  EXPECT_EQ(rig_json(central_, {"sessions"}), before);
  EXPECT_EQ(cluster_.query("central", "SELECT count(*) FROM reading_blocks"), "0");

  const json again = push(a);
  ASSERT_EQ(again["pushed"].size(), 2u);
  EXPECT_EQ(again["pushed"][0]["outcome"], "unchanged");
  EXPECT_EQ(again["pushed"][1]["outcome"], "added");
  const json sessions = rig_json(central_, {"sessions"})["sessions"];
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[1]["pairs"], 200000);
  EXPECT_EQ(cluster_.query("central", "SELECT count(*), sum(count) FROM reading_blocks"),
            "196|200000");  // 1024 readings a block, each once
  const ProcessResult fitted = rig(a, {"fit", "2"});
  ASSERT_EQ(fitted.status, 0) << fitted.err;
  const int64_t big = sessions[1]["id"].get<int64_t>();
  ASSERT_EQ(rig(central_, {"fit", std::to_string(big)}).status, 0);
  EXPECT_EQ(rig_json(a, {"report", "2"})["result"]["parameters"],
            rig_json(central_, {"report", std::to_string(big)})["result"]["parameters"]);
}

TEST_F(CentralStore, RunsAndImportsStayOnTheRigAndPushNeedsACentralUrl) {
  const std::string a = rig_db("rig-a");
  import_paper(a, "MAG-A");
  for (std::vector<std::string> args :
       {std::vector<std::string>{"import", kData + "/paper-table1.csv"},
        {"run", "procedures/examples/paper.toml", "--yes"},
        {"resume", "1", "--yes"}}) {
    const ProcessResult r = rig(central_, args);
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("rig push --to"), std::string::npos) << args[0] << ": " << r.err;
  }
  const ProcessResult no_url = rig(a, {"push", "--to", rig_db("other")});
  EXPECT_EQ(no_url.status, 2);
  EXPECT_NE(no_url.err.find("postgresql://"), std::string::npos) << no_url.err;
  const ProcessResult unset = run_process({kRig, "--db", a, "push"}, {"RIG_CENTRAL="});
  EXPECT_EQ(unset.status, 2);
  EXPECT_NE(unset.err.find("$RIG_CENTRAL"), std::string::npos) << unset.err;
  const ProcessResult env =
      run_process({kRig, "--db", a, "--json", "push"}, {"RIG_CENTRAL=" + central_});
  ASSERT_EQ(env.status, 0) << env.err;
  EXPECT_EQ(json::parse(env.out)["pushed"][0]["outcome"], "added");
  const ProcessResult down =
      rig(a, {"push", "--to", "postgresql://rig@/nothing?host=/nonexistent"});
  EXPECT_EQ(down.status, 1);
  EXPECT_NE(down.err.find("cannot connect to the central store"), std::string::npos) << down.err;
}

}  // namespace
}  // namespace rig::testing
