// `rig validate` run as a user runs it: the real executable, its output and exit status.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "procedure_test_util.h"
#include "process.h"

namespace rig::procedures {
namespace {

using rig::testing::ProcessResult;
using rig::testing::run_process;

ProcessResult rig(std::vector<std::string> args) {
  args.insert(args.begin(), RIG_BINARY);
  return run_process(args);
}

TEST(ValidateCommand, PrintsThePaperPlanAndExitsZero) {
  const ProcessResult r = rig({"validate", testing::kExamples + "/paper.toml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("procedure paper"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("phase reference"), std::string::npos);
  EXPECT_NE(r.out.find("phase carrier  carrier=on"), std::string::npos);
  EXPECT_NE(r.out.find("v5"), std::string::npos);
  EXPECT_NE(r.out.find("total: moves"), std::string::npos);
}

TEST(ValidateCommand, JsonHasPhasesStepsAndEstimates) {
  const ProcessResult r = rig(
      {"--json", "validate", testing::kExamples + "/sphere24.toml", "--rig", RIG_DEFAULT_PROFILE});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_TRUE(json["ok"].get<bool>());
  EXPECT_EQ(json["rig"], "rig-sim");
  EXPECT_EQ(json["ordering"], "shortest-time");
  ASSERT_EQ(json["phases"].size(), 2u);
  EXPECT_EQ(json["phases"][0]["steps"].size(), 24u);
  EXPECT_LT(json["phases"][0]["estimate"]["move_s"].get<double>(),
            json["phases"][0]["as_written_move_s"].get<double>());
  EXPECT_GT(json["estimate"]["total_s"].get<double>(), 0);
}

// Issue 27: the predicted standard errors in the lab's units, and the figure of merit.
TEST(ValidateCommand, PrintsThePredictedStandardErrorsInTheLabsUnits) {
  const ProcessResult text =
      rig({"validate", testing::kExamples + "/attitude24.toml", "--rig", RIG_DEFAULT_PROFILE});
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* part :
       {"predicted standard errors (one phase against a stated field", "  nT: b1 ", "  ppm: A11 ",
        "  arcsec: angle about x ", "test after RMS ", "figure of merit over "})
    EXPECT_NE(text.out.find(part), std::string::npos) << part << "\n" << text.out;

  const ProcessResult r = rig(
      {"--json", "validate", testing::kExamples + "/sphere24.toml", "--rig", RIG_DEFAULT_PROFILE});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json p = nlohmann::json::parse(r.out).at("prediction");
  ASSERT_EQ(p.at("standard_errors").size(), 12u);  // A11..A33 in ppm, b1..b3 in nT
  double worst_b = 0;
  for (const auto& f : p.at("standard_errors")) {
    const std::string name = f.at("name");
    EXPECT_EQ(f.at("unit"), name[0] == 'b' ? "nT" : "ppm") << name;
    EXPECT_GT(f.at("std_error").get<double>(), 0) << name;
    if (name[0] == 'b') worst_b = std::max(worst_b, f.at("std_error").get<double>());
  }
  const double minutes =
      nlohmann::json::parse(r.out).at("estimate").at("total_s").get<double>() / 60;
  EXPECT_DOUBLE_EQ(p.at("rig_minutes").get<double>(), minutes);
  EXPECT_DOUBLE_EQ(p.at("offset_merit_nT_sqrt_min").get<double>(), worst_b * std::sqrt(minutes));
  EXPECT_NE(p.at("basis").get<std::string>().find("paired"), std::string::npos);
}

TEST(ValidateCommand, EveryExampleValidatesAgainstTheDefaultProfile) {
  for (const char* name :
       {"paper.toml", "sphere24.toml", "quick6.toml", "plane-scan.toml", "attitude24.toml"}) {
    const ProcessResult r =
        rig({"validate", testing::kExamples + "/" + name, "--rig", RIG_DEFAULT_PROFILE});
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_EQ(r.err, "") << name;
  }
}

TEST(ValidateCommand, PrintsThePlaneScanPlanInTheOrderWritten) {
  const ProcessResult r = rig({"validate", testing::kExamples + "/plane-scan.toml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("procedure plane-scan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ordering as-written; model orthogonality: 75 fit attitudes"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("phase scan  carrier=off"), std::string::npos) << r.out;
  const auto first = r.out.find("scan-x-f000"), turn = r.out.find("scan-x-f360"),
             back = r.out.find("scan-x-b330"), last = r.out.find("scan-z-b000");
  ASSERT_NE(last, std::string::npos) << r.out;
  EXPECT_LT(first, turn);
  EXPECT_LT(turn, back);
  EXPECT_LT(back, last);
  EXPECT_NE(r.out.find("total: moves"), std::string::npos);
}

TEST(ValidateCommand, PlaneScanJsonHasTheStepsAndTheirEstimates) {
  const ProcessResult r = rig({"--json", "validate", testing::kExamples + "/plane-scan.toml"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["model"], "orthogonality");
  ASSERT_EQ(json["phases"].size(), 1u);
  const auto& steps = json["phases"][0]["steps"];
  ASSERT_EQ(steps.size(), 75u);
  EXPECT_EQ(steps[12]["label"], "scan-x-f360");
  EXPECT_EQ(steps[12]["commanded"]["phi_deg"], 360.0);
  EXPECT_EQ(steps[12]["theta_deg"], 90.0);
  EXPECT_GT(json["estimate"]["move_s"].get<double>(), 0);
}

TEST(ValidateCommand, ParseErrorsExitTwoWithFileAndLine) {
  rig::testing::TempDir dir;
  const auto file = dir / "bad.toml";
  rig::testing::write_text(
      file, "name = \"bad\"\nordering = \"random\"\n[[phase]]\nname = \"r\"\nfixtures = {}\n");
  const ProcessResult r = rig({"validate", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(file.string() + ":2: 'ordering' must be"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":5: unknown key 'phase[1].fixtures'"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(ValidateCommand, LimitErrorsExitTwoAndListEveryProblem) {
  rig::testing::TempDir dir;
  const auto file = dir / "limits.toml";
  rig::testing::write_text(file,
                           "name = \"l\"\n[[phase]]\nname = \"r\"\nfixture = { coil = true }\n"
                           "[[attitude]]\nlabel = \"up\"\nphi = 0\ngamma = 120\ntheta = 0\n"
                           "[[generate]]\nkind = \"paper\"\n");
  const ProcessResult r = rig({"--json", "validate", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(file.string() + ":5: attitude 'up': gamma = 120 is outside the limits"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(file.string() + ":2: phase 'r': fixture output 'coil'"), std::string::npos)
      << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_FALSE(json["ok"].get<bool>());
  EXPECT_EQ(json["errors"].size(), 2u);
  EXPECT_EQ(json["errors"][0]["line"], 5);
}

// Issue 26: the file's own problems and the limits' in one pass, where the docs say "all at
// once" (before, the gamma limit showed only once the ordering was fixed).
TEST(ValidateCommand, ParseAndLimitErrorsComeInOnePass) {
  rig::testing::TempDir dir;
  const auto file = dir / "both.toml";
  rig::testing::write_text(file,
                           "name = \"b\"\nordering = \"random\"\n[[phase]]\nname = \"r\"\n"
                           "[[attitude]]\nlabel = \"up\"\nphi = 0\ngamma = 120\ntheta = 0\n"
                           "[[generate]]\nkind = \"paper\"\n");
  const ProcessResult r = rig({"--json", "validate", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(file.string() + ":2: 'ordering' must be"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":5: attitude 'up': gamma = 120 is outside the limits"),
            std::string::npos)
      << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_FALSE(json["ok"].get<bool>());
  ASSERT_EQ(json["errors"].size(), 2u) << r.out;
  EXPECT_EQ(json["errors"][0]["line"], 2);
  EXPECT_EQ(json["errors"][1]["line"], 5);
}

TEST(ValidateCommand, MissingFilesExitTwo) {
  EXPECT_EQ(rig({"validate", "/nonexistent/p.toml"}).status, 2);
  const ProcessResult r =
      rig({"validate", testing::kExamples + "/paper.toml", "--rig", "/nonexistent/rig.toml"});
  EXPECT_EQ(r.status, 2) << r.err;
}

// `rig validate` of `text`, written to a procedure file in `dir`: its result and the file.
std::pair<ProcessResult, std::string> validate_text(const rig::testing::TempDir& dir,
                                                    const std::string& text) {
  const auto file = dir / "procedure.toml";
  rig::testing::write_text(file, text);
  return {rig({"validate", file.string()}), file.string()};
}

// Issue 24: a label is held to the rule of every way in (rig/db/label_rule.h): a NUL, an
// escape sequence or a label of 300 bytes is refused with the file and line, before any move.
TEST(ValidateCommand, LabelsWithControlCharactersOrTooLongAreRefusedWithTheLine) {
  rig::testing::TempDir dir;
  const auto [r, file] = validate_text(
      dir,
      "name = \"l\"\n[[phase]]\nname = \"reference\"\n[[generate]]\nkind = \"paper\"\n"
      "[[attitude]]\nlabel = \"q\\u0000x\"\nphi = 0\ngamma = 0\ntheta = 10\n"
      "[[attitude]]\nlabel = \"t\\u001b]0;x\\u0007\"\nphi = 0\ngamma = 0\ntheta = 20\n"
      "[[attitude]]\nlabel = \"" +
          std::string(300, 'w') + "\"\nphi = 0\ngamma = 0\ntheta = 30\n");
  EXPECT_EQ(r.status, 2) << r.out;
  for (const char* problem : {":7: 'attitude[1].label' has control character U+0000",
                              ":12: 'attitude[2].label' has control character U+001B",
                              ":17: 'attitude[3].label' is 300 bytes long"})
    EXPECT_NE(r.err.find(file + problem), std::string::npos) << problem << "\n" << r.err;
}

// Issue 24, finding 10: a grid too large to count in an integer is said as it is.
TEST(ValidateCommand, AHugeGridIsRefusedWithItsSizeNotAnOverflowedOne) {
  rig::testing::TempDir dir;
  const auto [r, file] =
      validate_text(dir,
                    "name = \"g\"\n[[phase]]\nname = \"reference\"\n[[generate]]\nkind = \"grid\"\n"
                    "phi = { from = 0, to = 360, step = 1e-7 }\n"
                    "gamma = { from = -90, to = 90, step = 1e-7 }\n"
                    "theta = { from = 0, to = 360, step = 1e-7 }\n");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find(file + ":4: grid of 2.33e+28 attitudes: at most"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("-9223372036854775808"), std::string::npos) << r.err;
}

// Issue 24, finding 10: a procedure or profile that never ends is read no further than the
// size a rig file may have, and refused.
TEST(ValidateCommand, AnEndlessProcedureOrProfileIsRefusedWithExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"validate", "/dev/zero"},
        {"validate", testing::kExamples + "/paper.toml", "--rig", "/dev/zero"}}) {
    const ProcessResult r = rig(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("/dev/zero"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("larger than 4 MiB"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace rig::procedures
