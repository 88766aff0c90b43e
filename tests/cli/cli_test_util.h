// Fixture for the command-line tests: a temp dir with its own database, and `rig(...)` to run
// the real executable against it.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.h"

namespace rig::testing {

inline const std::string kRig = RIG_BINARY;
inline const std::string kData = RIG_TEST_DATA_DIR;

class RigCommand : public ::testing::Test {
 protected:
  ProcessResult rig(std::vector<std::string> args) const {
    args.insert(args.begin(), {kRig, "--db", db_path()});
    return run_process(args);
  }
  nlohmann::json rig_json(std::vector<std::string> args) const {
    args.insert(args.begin(), "--json");
    const ProcessResult r = rig(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }
  std::string db_path() const { return (dir_ / "rig.db").string(); }
  std::string import_paper() const {
    const ProcessResult r = rig({"import", kData + "/paper-table1.csv", "--sensor", "FVM-400"});
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out.substr(0, r.out.find('\n'));
  }

  TempDir dir_;
};

}  // namespace rig::testing
