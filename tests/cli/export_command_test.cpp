#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

TEST_F(RigCommand, JsonExportFollowsTheVersionedContract) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const auto file = dir_ / "cal.json";
  ASSERT_EQ(rig({"export", "1", "--format", "json", "-o", file.string()}).status, 0);
  const json e = json::parse(read_text(file));
  EXPECT_EQ(e["format"], "rig-calibration");
  EXPECT_EQ(e["format_version"], 1);
  EXPECT_EQ(e["session"]["id"], 1);
  EXPECT_EQ(e["session"]["sensor"], "FVM-400");
  EXPECT_EQ(e["fit"]["id"], 1);
  EXPECT_EQ(e["fit"]["model"], "affine");
  EXPECT_EQ(e["fit"]["loss"], "l2");
  EXPECT_TRUE(e["fit"].contains("created"));
  ASSERT_EQ(e["correction"]["M"].size(), 3u);
  ASSERT_EQ(e["correction"]["M"][0].size(), 3u);
  ASSERT_EQ(e["correction"]["b"].size(), 3u);
  ASSERT_EQ(e["model"]["A"].size(), 3u);
  EXPECT_EQ(e["model"]["b"], e["correction"]["b"]);
  for (const char* key : {"min", "max", "mean", "rms", "max_abs"}) {
    EXPECT_TRUE(e["stats"]["fit"]["before"].contains(key)) << key;
    EXPECT_TRUE(e["stats"]["fit"]["after"].contains(key)) << key;
  }
  EXPECT_EQ(e["stats"]["fit"]["n"], 8);
  EXPECT_TRUE(e["stats"].contains("cv"));
  ASSERT_EQ(e["readings"].size(), 8u);
  EXPECT_EQ(e["readings"][0]["label"], "t1");
  EXPECT_FALSE(e["readings"][0]["outlier"].get<bool>());
  // M is the inverse of A.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double ma = 0;
      for (int k = 0; k < 3; ++k) ma += e["correction"]["M"][i][k].get<double>() * e["model"]["A"][k][j].get<double>();
      EXPECT_NEAR(ma, i == j ? 1.0 : 0.0, 1e-12);
    }
  }
}

TEST_F(RigCommand, CsvExportListsTheCoefficients) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const ProcessResult r = rig({"export", "1", "--format", "csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("name,value\nM11,", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\nb3,"), std::string::npos);
  EXPECT_NE(r.out.find("\nA33,"), std::string::npos);
}

TEST_F(RigCommand, ExportWithoutAFitExitsTwo) {
  import_paper();
  EXPECT_EQ(rig({"export", "1", "--format", "json"}).status, 2);
  EXPECT_EQ(rig({"export", "1", "--format", "xml"}).status, 2);
}

// The C header compiled by the system compiler corrects the paper's carrier readings to the
// same totals the solver reports: |F^| - |F| equals the exported after error of each reading.
TEST_F(RigCommand, CHeaderCompilesAndAppliesTheSameCorrection) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const auto header = dir_ / "rig_calibration.h";
  ASSERT_EQ(rig({"export", "1", "--format", "c-header", "-o", header.string()}).status, 0);
  const json e = rig_json({"export", "1", "--format", "json"});

  const auto program = dir_ / "apply.c";
  write_text(program,
             "#include <math.h>\n#include <stdio.h>\n#include \"rig_calibration.h\"\n"
             "int main(void) {\n"
             "  double fm[3], f[3], out[3];\n"
             "  while (scanf(\"%lf %lf %lf %lf %lf %lf\", &f[0], &f[1], &f[2], &fm[0], &fm[1], &fm[2]) == 6) {\n"
             "    rig_calibration_apply(fm, out);\n"
             "    printf(\"%.6f\\n\", sqrt(out[0]*out[0]+out[1]*out[1]+out[2]*out[2]) -\n"
             "                       sqrt(f[0]*f[0]+f[1]*f[1]+f[2]*f[2]));\n"
             "  }\n  return 0;\n}\n");
  const auto exe = dir_ / "apply";
  // Firmware toolchains vary: the header must be clean C89 and C99 (and C++, which rig is).
  const ProcessResult c89 = run_process({"/usr/bin/cc", "-std=c89", "-pedantic", "-Wall", "-Wextra",
                                         "-Werror", "-o", exe.string(), program.string(), "-lm"});
  ASSERT_EQ(c89.status, 0) << c89.err;
  const ProcessResult cc = run_process({"/usr/bin/cc", "-std=c99", "-pedantic", "-Wall", "-Wextra",
                                        "-Werror", "-o", exe.string(), program.string(), "-lm"});
  ASSERT_EQ(cc.status, 0) << cc.err;

  // Table 1 rows: reference then carrier reading.
  const auto input = dir_ / "in.txt";
  write_text(input,
             "-17811 24485 35504 -16214 25628 36443\n-7045 22012 40520 -5469 23690 42141\n"
             "29391 15450 33113 29270 17596 36119\n25133 -16369 35879 25189 -13637 38534\n"
             "23255 -33138 23351 22723 -30912 25120\n-7251 -24485 39032 -6156 -22245 40098\n"
             "-35568 -15028 26358 -33554 -13592 25781\n-15612 -530 43866 -13992 1413 45620\n");
  const ProcessResult applied = run_process({"/bin/sh", "-c", exe.string() + " < " + input.string()});
  ASSERT_EQ(applied.status, 0) << applied.err;
  std::istringstream lines(applied.out);
  for (int k = 0; k < 8; ++k) {
    double after = 0;
    ASSERT_TRUE(lines >> after) << applied.out;
    EXPECT_NEAR(after, e["readings"][k]["after"].get<double>(), 1e-4) << "reading " << k;
  }
}

}  // namespace
}  // namespace rig::testing
