// Fixture for the command-line tests: a temp dir with its own database, and `rig(...)` to run
// the real executable against it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.h"
#include "sanitizers.h"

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

// A sphere of 50 000 nT references (a golden-angle spiral), a carrier's A and b, and a
// deterministic pseudo-noise of about 10 nT; every `test_every`th reading in the test set (none
// when 0). Labels s000000, s000001, ...
inline void write_spiral_csv(const std::filesystem::path& file, int n, int test_every = 10) {
  std::string text =
      "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
  char row[200];
  uint64_t state = 25;
  const auto noise = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return 20.0 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
  };
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = 2.399963 * i;
    const double fx = 50000 * r * std::cos(phi), fy = 50000 * r * std::sin(phi), fz = 50000 * z;
    const double mx = 1.03 * fx - 0.06 * fy + 0.02 * fz + 580 + noise();
    const double my = 0.001 * fx + 1.02 * fy + 0.008 * fz - 250 + noise();
    const double mz = 0.04 * fx + 0.0006 * fy + 0.99 * fz + 375 + noise();
    std::snprintf(row, sizeof row, "s%06d,%s,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", i,
                  test_every > 0 && i % test_every == test_every - 1 ? "test" : "fit",
                  std::fmod(phi * 57.29577951, 360.0), std::asin(z) * 57.29577951,
                  std::fmod(0.37 * i, 360.0), fx, fy, fz, mx, my, mz);
    text += row;
  }
  std::ofstream(file, std::ios::binary) << text;
}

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
