// The firmware exports: every --units choice applied in its units gives the same corrected
// field, and two C headers with different prefixes live in one program (docs/export-format.md).
#include <gtest/gtest.h>

#include "export_test_util.h"

namespace rig::testing {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// M and b from `rig export --format csv`.
void read_csv_correction(const std::string& text, Matrix3d* M, Vector3d* b) {
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "name,value");
  while (std::getline(lines, line)) {
    const auto comma = line.find(',');
    const std::string name = line.substr(0, comma);
    // The fit's standing rows (fit_status, accepted_by, ...) and its drift statement are text:
    // docs/export-format.md.
    if (name == "fit_status" || name == "accepted_by" || name == "accepted_at" ||
        name == "gate_reason" || name == "drift_correction")
      continue;
    const double value = std::stod(line.substr(comma + 1));
    if (name.size() == 3 && name[0] == 'M') (*M)(name[1] - '1', name[2] - '1') = value;
    if (name.size() == 2 && name[0] == 'b') (*b)(name[1] - '1') = value;
  }
}

TEST_F(RigCommand, EveryUnitAppliedInItsUnitsGivesTheSameCorrectedField) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const auto pairs = raw_pairs(rig_json({"show", "1"}));
  Matrix3d M_nT;
  Vector3d b_nT;
  read_csv_correction(rig({"export", "1", "--format", "csv"}).out, &M_nT, &b_nT);
  struct Unit {
    std::vector<std::string> args;
    double nT_per_unit;
  };
  const std::vector<Unit> units = {{{"--units", "nT"}, 1.0},
                                   {{"--units", "uT"}, 1e3},
                                   {{"--units", "mG"}, 1e2},
                                   {{"--units", "G"}, 1e5},
                                   {{"--units", "LSB", "--lsb-per-unit", "1090"}, 1e5 / 1090}};
  for (const Unit& u : units) {
    std::vector<std::string> args = {"export", "1", "--format", "csv"};
    args.insert(args.end(), u.args.begin(), u.args.end());
    const ProcessResult r = rig(args);
    ASSERT_EQ(r.status, 0) << r.err;
    Matrix3d M;
    Vector3d b;
    read_csv_correction(r.out, &M, &b);
    EXPECT_EQ(M, M_nT) << u.args[1];  // dimensionless
    for (const RawPair& p : pairs) {
      const Vector3d in_units = M * (p.measured / u.nT_per_unit - b);
      const Vector3d reference = M_nT * (p.measured - b_nT);
      EXPECT_LT((u.nT_per_unit * in_units - reference).norm(), 1e-6) << u.args[1] << " " << p.label;
    }
  }
  // The header says which units.
  const ProcessResult header =
      rig({"export", "1", "--format", "c-header", "--units", "LSB", "--lsb-per-unit", "1090"});
  ASSERT_EQ(header.status, 0) << header.err;
  EXPECT_NE(header.out.find("raw reading Fm in LSB (1090 LSB/G"), std::string::npos) << header.out;
  EXPECT_NE(header.out.find("measured_LSB[3]"), std::string::npos);
}

// Two sensors in one firmware: headers with their own prefixes (one float in uT, one double in
// nT) compile together as C99 and C89 and correct each session's raw readings to rig's totals.
TEST_F(RigCommand, TwoHeadersWithDifferentPrefixesCompileTogetherAndGiveRigsNumbers) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const auto csv = dir_ / "second.csv";
  write_text(csv,
             synthetic_csv(rotation_deg(3, Vector3d(0, 1, 1)) * 1.02, Vector3d(900, 50, -300)));
  ASSERT_EQ(rig({"import", csv.string(), "--sensor", "second"}).status, 0);
  ASSERT_EQ(rig({"fit", "2"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  ASSERT_EQ(rig({"accept", "2", "--fit", "2"}).status, 0);  // a firmware export takes it
  const auto a = dir_ / "mag_a.h", b = dir_ / "mag_b.h";
  ASSERT_EQ(
      rig({"export", "1", "--format", "c-header", "--symbol-prefix", "mag_a_", "-o", a.string()})
          .status,
      0);
  const ProcessResult made = rig({"export", "2", "--format", "c-header", "--symbol-prefix",
                                  "mag_b_", "--type", "float", "--units", "uT", "-o", b.string()});
  ASSERT_EQ(made.status, 0) << made.err;
  const std::string header_b = read_text(b);
  EXPECT_NE(header_b.find("#ifndef mag_b_H"), std::string::npos);  // the prefix's own case
  EXPECT_NE(header_b.find("static const float mag_b_M[3][3]"), std::string::npos);
  EXPECT_NE(header_b.find("f, "), std::string::npos);  // float literals

  // Input lines: sensor (0 or 1), reference nT, raw reading nT.
  std::ostringstream input;
  input.precision(17);
  std::vector<double> expected;
  for (int s = 0; s < 2; ++s) {
    const std::string id = std::to_string(s + 1);
    const auto after = after_errors(rig_json({"export", id, "--format", "json"}));
    for (const RawPair& p : raw_pairs(rig_json({"show", id}))) {
      input << s << ' ' << p.reference.norm() << ' ' << p.measured(0) << ' ' << p.measured(1) << ' '
            << p.measured(2) << '\n';
      expected.push_back(after.at(p.label));
    }
  }
  const auto program = dir_ / "two.c";
  write_text(program,
             "#include <math.h>\n#include <stdio.h>\n#include \"mag_a.h\"\n#include \"mag_b.h\"\n"
             "int main(void) {\n"
             "  int s;\n  double f, raw[3], out[3];\n  float raw_uT[3], out_uT[3];\n"
             "  while (scanf(\"%d %lf %lf %lf %lf\", &s, &f, &raw[0], &raw[1], &raw[2]) == 5) {\n"
             "    if (s == 0) {\n      mag_a_apply(raw, out);\n    } else {\n"
             "      raw_uT[0] = (float)(raw[0] / 1000); raw_uT[1] = (float)(raw[1] / 1000);\n"
             "      raw_uT[2] = (float)(raw[2] / 1000);\n      mag_b_apply(raw_uT, out_uT);\n"
             "      out[0] = 1000.0 * out_uT[0]; out[1] = 1000.0 * out_uT[1]; out[2] = 1000.0 * "
             "out_uT[2];\n"
             "    }\n"
             "    printf(\"%.6f\\n\", sqrt(out[0]*out[0]+out[1]*out[1]+out[2]*out[2]) - f);\n"
             "  }\n  return 0;\n}\n");
  write_text(dir_ / "in.txt", input.str());
  const auto exe = dir_ / "two";
  for (const char* standard : {"-std=c89", "-std=c99"}) {
    const ProcessResult cc =
        run_process({"/usr/bin/cc", standard, "-pedantic", "-Wall", "-Wextra", "-Werror", "-I",
                     dir_.path().string(), "-o", exe.string(), program.string(), "-lm"});
    ASSERT_EQ(cc.status, 0) << standard << ": " << cc.err;
  }
  const ProcessResult ran =
      run_process({"/bin/sh", "-c", exe.string() + " < " + (dir_ / "in.txt").string()});
  ASSERT_EQ(ran.status, 0) << ran.err;
  std::istringstream lines(ran.out);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    double after = 0;
    ASSERT_TRUE(lines >> after) << ran.out;
    // Double: to the printed digits; float in uT: a float's 24 bits of 50 uT are ~3e-3 nT.
    EXPECT_NEAR(after, expected[k], k < 8 ? 1e-4 : 0.05) << "reading " << k;
  }
}

TEST_F(RigCommand, JsonExportCarriesTheFullCovarianceWithTheParameterNames) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const nlohmann::json e = rig_json({"export", "1", "--format", "json"});
  const nlohmann::json report = rig_json({"report", "1", "--format", "json"});
  const auto& cov = e.at("covariance");
  ASSERT_TRUE(cov.is_object()) << e.dump();
  ASSERT_EQ(cov.at("parameters").size(), 12u);
  ASSERT_EQ(cov.at("matrix").size(), 12u);
  const auto& parameters = report.at("result").at("parameters");
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(cov["parameters"][i], parameters[i]["name"]);
    ASSERT_EQ(cov["matrix"][i].size(), 12u);
    const double variance = cov["matrix"][i][i].get<double>();
    EXPECT_NEAR(std::sqrt(variance), parameters[i]["std_error"].get<double>(),
                1e-9 * (1 + parameters[i]["std_error"].get<double>()));
    for (std::size_t j = 0; j < 12; ++j)
      EXPECT_DOUBLE_EQ(cov["matrix"][i][j].get<double>(), cov["matrix"][j][i].get<double>());
  }
}

}  // namespace
}  // namespace rig::testing
