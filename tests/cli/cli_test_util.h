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

// The peak resident memory (KiB) of one run of `argv`, as /usr/bin/time measures it (in a
// process of its own: this one's peak would count for a child it spawned itself).
inline long peak_rss_kib(std::vector<std::string> argv, ProcessResult* result) {
  argv.insert(argv.begin(), {"/usr/bin/time", "-f", "peak %M"});
  *result = run_process(argv);
  const std::size_t at = result->err.rfind("peak ");
  return at == std::string::npos ? -1 : std::stol(result->err.substr(at + 5));
}

// -fsanitize=address (scripts/sanitize): GCC says so with a macro, clang with a feature.
#if defined(__SANITIZE_ADDRESS__)
#define RIG_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIG_UNDER_ASAN 1
#endif
#endif
#ifndef RIG_UNDER_ASAN
#define RIG_UNDER_ASAN 0
#endif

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
