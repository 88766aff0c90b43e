// The central store's tests (issue 16): a throwaway PostgreSQL cluster of the test's own, rig
// databases made by the real `rig demo` (a run against the simulator over Modbus TCP) and
// `rig import`, and the real `rig` executable pushing and reading.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pg_cluster.h"
#include "process.h"

namespace rig::testing {

inline const std::string kRig = RIG_BINARY;
inline const std::string kData = RIG_TEST_DATA_DIR;

class CentralStore : public ::testing::Test {
 public:
  // `rig --db DB args...`
  ProcessResult rig(const std::string& db, std::vector<std::string> args) const {
    args.insert(args.begin(), {kRig, "--db", db});
    return run_process(args);
  }
  nlohmann::json rig_json(const std::string& db, std::vector<std::string> args) const {
    args.insert(args.begin(), "--json");
    const ProcessResult r = rig(db, args);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  std::string rig_db(const std::string& name) const { return (dir_ / (name + ".db")).string(); }
  // A whole simulated calibration run (and its fit) into `db`.
  void demo(const std::string& db, int seed) const {
    const ProcessResult r =
        run_process({kRig, "--db", db, "demo", "--speed", "1000", "--seed", std::to_string(seed)});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  void import_paper(const std::string& db, const std::string& sensor) const {
    const ProcessResult r = rig(db, {"import", kData + "/paper-table1.csv", "--sensor", sensor});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  nlohmann::json push(const std::string& db) const {
    return rig_json(db, {"push", "--to", central_});
  }
  // The session of `central` with this UUID: its central id.
  int64_t central_id(const std::string& uuid) const {
    const nlohmann::json listed = rig_json(central_, {"sessions"});  // outlives the loop
    for (const auto& s : listed["sessions"])
      if (s["uuid"] == uuid) return s["id"].get<int64_t>();
    ADD_FAILURE() << "no session " << uuid << " centrally";
    return 0;
  }

 protected:
  PgCluster cluster_;
  TempDir dir_;
  std::string central_ = cluster_.create_database("central");
};

// The same JSON with the ids each store gives its own rows left out: sessions, steps and fits
// are numbered by each store, and a pushed session records where it came from.
inline nlohmann::json without_ids(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("origin");
    for (const char* key : {"id", "session", "fit", "latest_fit", "session_id", "central_id"})
      if (j.contains(key) && (j[key].is_number() || j[key].is_null())) j.erase(key);
    for (auto& [key, value] : j.items()) value = without_ids(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_ids(value);
  }
  return j;
}

}  // namespace rig::testing
