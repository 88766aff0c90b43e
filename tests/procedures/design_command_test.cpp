// `rig design` run as a user runs it: the file it writes is a procedure `rig validate` reads
// back with the same prediction, on both shipped profiles; bad input exits 2 and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "procedure_test_util.h"
#include "process.h"

namespace rig::procedures {
namespace {

using rig::testing::ProcessResult;
using rig::testing::run_process;

TEST(DesignCommand, WritesAProcedureThatValidatesWithTheSamePrediction) {
  const rig::testing::TempDir dir;
  const std::string file = (dir.path() / "designed.toml").string();
  const ProcessResult designed =
      run_process({RIG_BINARY, "--json", "design", "--model", "attitude", "--target",
                   "b=0.5nT,A=20ppm", "--test", "3", "--rig", RIG_DEFAULT_PROFILE, "-o", file});
  ASSERT_EQ(designed.status, 0) << designed.err;
  const nlohmann::json design = nlohmann::json::parse(designed.out);
  const ProcessResult validated =
      run_process({RIG_BINARY, "--json", "validate", file, "--rig", RIG_DEFAULT_PROFILE});
  ASSERT_EQ(validated.status, 0) << validated.err;
  const nlohmann::json validate = nlohmann::json::parse(validated.out);
  EXPECT_EQ(validate.at("prediction"), design.at("prediction"));
  EXPECT_EQ(validate.at("estimate"), design.at("estimate"));
  EXPECT_EQ(validate.at("design").at("test_attitudes"), 3);
  for (const auto& f : validate.at("prediction").at("standard_errors")) {
    const std::string unit = f.at("unit");
    if (unit == "nT") {
      EXPECT_LE(f.at("std_error").get<double>(), 0.5) << f;
    } else if (unit == "ppm") {
      EXPECT_LE(f.at("std_error").get<double>(), 20.0) << f;
    }
  }
  // The other shipped profile: within its limits too (it has no noise model: no prediction).
  const ProcessResult plc = run_process({RIG_BINARY, "validate", file, "--rig", RIG_PLC_PROFILE});
  EXPECT_EQ(plc.status, 0) << plc.err;
  // The provenance and the prediction are in the file's comments.
  const ProcessResult text =
      run_process({RIG_BINARY, "design", "--model", "attitude", "--target", "b=0.5nT,A=20ppm",
                   "--test", "3", "--rig", RIG_DEFAULT_PROFILE});
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* part : {"# Designed by `rig design`", "# Predicted standard errors",
                           "#   arcsec: angle about x", "[[attitude]]", "set = \"test\""})
    EXPECT_NE(text.out.find(part), std::string::npos) << part << "\n" << text.out;
}

TEST(DesignCommand, BadInputExitsTwoWithAClearMessageAndWritesNothing) {
  const rig::testing::TempDir dir;
  const std::string file = (dir.path() / "never.toml").string();
  const struct {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{"--model", "quadratic", "--target", "b=1nT"}, "--model: 'quadratic'"},
      {{"--target", "b=1uT"}, "--target: 'b=1uT': the value must be a number > 0 in nT"},
      {{"--target", "c=1nT"}, "--target: 'c=1nT': expected b=<nT>nT"},
      {{"--target", "b=0.001nT"}, "--target: no design within the limits of rig 'rig-sim'"},
      {{"--target", "b=1nT", "--minutes", "3"}, "give exactly one of them"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{RIG_BINARY, "design", "--rig", RIG_DEFAULT_PROFILE, "-o", file};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const ProcessResult r = run_process(args);
    EXPECT_EQ(r.status, 2) << c.message << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(file)) << c.message;
  }
}

}  // namespace
}  // namespace rig::procedures
