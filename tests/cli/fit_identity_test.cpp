// Issue 25 reworked the import (streamed into blocks) and the fit's bookkeeping (the errors'
// summaries gathered without keeping them, the sphere coverage without a copy of the fields).
// Whatever a fit reports must stay the same to the last bit: the digests below are of the
// stored fit's report (`rig fit ID --json`, without the solver's time) as main made it before
// (7cf11ad: rig import, then rig fit with the options named; those of a fit set of every
// reading by main at c723bc9, before the fit read the readings as columns). Made with
//   RIG_GOLDEN_BINARY=/path/to/old/rig build/tests/cli/cli_tests --gtest_filter='FitIdentity*'
// which prints each digest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

std::string binary() {
  const char* golden = std::getenv("RIG_GOLDEN_BINARY");
  return golden ? golden : kRig;
}

// FNV-1a, 64 bits, as hex: enough to tell one document from another.
std::string digest(std::string_view text) {
  uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

class FitIdentity : public RigCommand {
 protected:
  // The digest of the stored fit's report of a fresh import of `csv`.
  std::string fit_digest(const std::string& csv, const std::vector<std::string>& options = {}) {
    const std::string db = (dir_ / ("fit" + std::to_string(++fits_) + ".db")).string();
    const ProcessResult imported = run_process({binary(), "--db", db, "import", csv});
    EXPECT_EQ(imported.status, 0) << imported.err;
    std::vector<std::string> fit = {binary(), "--db", db, "--json", "fit", "1"};
    fit.insert(fit.end(), options.begin(), options.end());
    const ProcessResult fitted = run_process(fit);
    EXPECT_EQ(fitted.status, 0) << fitted.err;
    json report = json::parse(fitted.out);
    json result = report.at("result");
    result.at("summary").erase("seconds");
    const std::string d = digest(result.dump());
    std::printf("%s %s: %s (after rms %.17g)\n", csv.c_str(), fitted.err.c_str(), d.c_str(),
                result.at("fit_set").at("after").at("rms").get<double>());
    return d;
  }
  int fits_ = 0;
};

TEST_F(FitIdentity, ThePaperTableFitsAsBefore) {
  const std::string paper = kData + "/paper-table1.csv";
  EXPECT_EQ(fit_digest(paper), "b94e91deb01f062d");                       // leave-one-out
  EXPECT_EQ(fit_digest(paper, {"--loss", "huber"}), "6de6e76b84527937");  // robust refits
}

TEST_F(FitIdentity, ASeededImportOf100000ReadingsFitsAsBefore) {
  const auto file = dir_ / "spiral.csv";
  write_spiral_csv(file, 100000);
  EXPECT_EQ(fit_digest(file.string()), "f2a2f53e98002e9b");  // 10 folds from their R factors
  const auto small = dir_ / "spiral-5000.csv";
  write_spiral_csv(small, 5000);
  EXPECT_EQ(fit_digest(small.string(), {"--loss", "huber"}), "b0a5529e30f2b2ef");  // 10 refits
  EXPECT_EQ(fit_digest(small.string(), {"--model", "scalar"}), "6d3e008ec5699182");
}

// Every reading in the fit set: the fit reads the store's columns themselves, without a copy of
// the fit set (solver::ReadingColumns, fit_data.h), and must report what main did.
TEST_F(FitIdentity, AFitSetOfEveryReadingFitsAsBefore) {
  const auto file = dir_ / "spiral-all.csv";
  write_spiral_csv(file, 100000, 0);
  EXPECT_EQ(fit_digest(file.string()), "50690a0b2f9cc795");  // 10 folds from their R factors
  const auto small = dir_ / "spiral-all-5000.csv";
  write_spiral_csv(small, 5000, 0);
  EXPECT_EQ(fit_digest(small.string(), {"--loss", "huber"}), "7b43e15929eb9ca6");  // 10 refits
  EXPECT_EQ(fit_digest(small.string(), {"--model", "scalar", "--loss", "cauchy"}),
            "0a1b10cfea0f9bff");
}

}  // namespace
}  // namespace rig::testing
