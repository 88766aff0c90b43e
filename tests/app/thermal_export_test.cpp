// What leaves the rig of a fit across temperature (issue 31, item 5): the C header's
// apply(raw, temperature) compiles in every standard the header claims and matches rig within
// 0.05 nT across the range; the JSON carries the coefficients with T0; the certificate states
// the range and the model; a format that carries M and b alone says what it leaves out. For
// the affine (attitude) and the scalar model's thermal forms alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app_test_util.h"
#include "process.h"
#include "rig/app/export/certificate.h"
#include "rig/app/export/export_formats.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/review/report_html.h"
#include "rig/app/review/thermal_report.h"
#include "thermal_run.h"

namespace rig::app::testing {
namespace {

using rig::testing::run_process;
using rig::testing::TempDir;
using rig::testing::write_text;

// Each for the vector form (the attitude model) and the total form (the scalar model): the
// exports take a ThermalFit whichever model made it.
class ThermalExport : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    id_ = run_thermal_points(store_, dir_.path(), "-20, 20, 60", false, 21);
    FitChoices choices;
    choices.thermal = "linear";
    choices.model = GetParam();
    report_ = fit_and_store(store_, id_, fit_request(choices, store_.session(id_)));
    ASSERT_TRUE(report_.fit.result.thermal);
  }

  ExportText exported(ExportFormat format, const ExportOptions& options = {}) {
    return render_export(report_, format, options, raw_readings(store_, report_));
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  int64_t id_ = 0;
  Report report_;
};

TEST_P(ThermalExport, TheCHeaderAppliesTheTemperatureAndMatchesRigAcrossTheRange) {
  const solver::ThermalFit& fit = report_.fit.result.thermal->fit;
  // Raw readings across -20..60 C: the fitted model's own inverse of three fields, so that the
  // header's output is compared with rig's correction at every temperature, not only the steps'.
  std::ostringstream input;
  input.precision(17);
  std::vector<solver::Vec3> expected;
  const solver::Vec3 fields[] = {
      {-17811.0, 24485.0, 35504.0}, {30000.0, -20000.0, 10000.0}, {0.0, 0.0, -48000.0}};
  for (double t = -20.0; t <= 60.0; t += 5.0) {
    for (const auto& f : fields) {
      const solver::Vec3 raw = fit.a_at(t) * f + fit.b_at(t) + solver::Vec3(3.0, -2.0, 1.0);
      input << t << ' ' << raw(0) << ' ' << raw(1) << ' ' << raw(2) << '\n';
      expected.push_back(fit.correct(raw, t));
    }
  }
  write_text(dir_ / "in.txt", input.str());
  struct Variant {
    const char* type;
    std::string c_type;
  };
  for (const Variant& v : {Variant{"double", "double"}, Variant{"float", "float"}}) {
    ExportOptions options;
    if (v.c_type == "float") options.c_type = CType::kFloat;
    const std::string header = exported(ExportFormat::kCHeader, options).text;
    EXPECT_NE(header.find("temperature_C"), std::string::npos) << header;
    EXPECT_NE(header.find("rig_calibration_T0_C = 20"), std::string::npos) << header;
    write_text(dir_ / "mag.h", header);
    const std::string t = v.type;
    const std::string program =
        "#include <stdio.h>\n#include \"mag.h\"\n"
        "int main(void) {\n  double temperature, raw[3];\n  " +
        t +
        " in[3], out[3], tc;\n"
        "  while (scanf(\"%lf %lf %lf %lf\", &temperature, &raw[0], &raw[1], &raw[2]) == 4) {\n"
        "    in[0] = (" +
        t + ")raw[0]; in[1] = (" + t + ")raw[1]; in[2] = (" + t +
        ")raw[2];\n"
        "    tc = (" +
        t +
        ")temperature;\n    rig_calibration_apply(in, tc, out);\n"
        "    printf(\"%.6f %.6f %.6f\\n\", (double)out[0], (double)out[1], (double)out[2]);\n"
        "  }\n  return 0;\n}\n";
    write_text(dir_ / "apply.c", program);
    write_text(dir_ / "apply.cpp", program);
    const std::vector<std::pair<std::string, std::string>> builds = {
        {"/usr/bin/cc", "-std=c89"},    {"/usr/bin/cc", "-std=c99"},
        {"/usr/bin/cc", "-std=c11"},    {"/usr/bin/cc", "-std=c17"},
        {"/usr/bin/c++", "-std=c++98"}, {"/usr/bin/c++", "-std=c++20"}};
    for (const auto& [compiler, standard] : builds) {
      const bool cpp = compiler == "/usr/bin/c++";
      const auto exe = dir_ / "apply";
      const auto made = run_process({compiler, standard, "-pedantic", "-Wall", "-Wextra", "-Werror",
                                     "-I", dir_.path().string(), "-o", exe.string(),
                                     (dir_ / (cpp ? "apply.cpp" : "apply.c")).string()});
      ASSERT_EQ(made.status, 0) << v.type << " " << standard << ": " << made.err;
      const auto ran =
          run_process({"/bin/sh", "-c", exe.string() + " < " + (dir_ / "in.txt").string()});
      ASSERT_EQ(ran.status, 0) << ran.err;
      std::istringstream lines(ran.out);
      for (std::size_t k = 0; k < expected.size(); ++k) {
        solver::Vec3 got;
        ASSERT_TRUE(lines >> got(0) >> got(1) >> got(2)) << ran.out;
        // A float's 24 bits of 50 000 nT are 3e-3 nT: within 0.05 nT either way.
        EXPECT_LT((got - expected[k]).norm(), 0.05) << v.type << " " << standard << " " << k;
      }
    }
  }
}

TEST_P(ThermalExport, TheJsonCarriesTheCoefficientsWithT0AndTheCsvSaysWhatItLeavesOut) {
  const auto j = nlohmann::json::parse(exported(ExportFormat::kJson).text);
  const solver::ThermalFit& fit = report_.fit.result.thermal->fit;
  ASSERT_TRUE(j.contains("thermal")) << j.dump(2);
  EXPECT_EQ(j["thermal"]["T0_C"].get<double>(), 20.0);
  EXPECT_EQ(j["thermal"]["order"], "linear");
  EXPECT_EQ(j["thermal"]["b_T"][0].get<double>(), fit.b1(0));
  EXPECT_EQ(j["thermal"]["s_T"][2].get<double>(), fit.s1(2));
  EXPECT_EQ(j["thermal"]["points_C"].size(), 3u);
  const ExportText csv = exported(ExportFormat::kCsv);
  ASSERT_FALSE(csv.warnings.empty());
  EXPECT_NE(csv.warnings.back().find("carries its correction at T0 alone"), std::string::npos)
      << csv.warnings.back();
  EXPECT_TRUE(exported(ExportFormat::kCHeader).warnings.empty());
}

TEST_P(ThermalExport, TheCertificateStatesTheRangeAndTheModel) {
  const Certificate c = make_certificate(store_, id_, "test", {report_.fit.id, true});
  ASSERT_TRUE(c.temperature);
  EXPECT_NE(c.temperature->find("calibrated from -2"), std::string::npos) << *c.temperature;
  EXPECT_NE(c.temperature->find("(points -20.0, 20.0, 60.0 C); holds over that range only"),
            std::string::npos)
      << *c.temperature;
  EXPECT_NE(c.temperature->find("Model: offsets linear and scale linear in T - T0, T0 = 20.0 C"),
            std::string::npos)
      << *c.temperature;
  EXPECT_NE(render_certificate_html(c).find("calibrated from -2"), std::string::npos);
  EXPECT_EQ(c.correction.size(), 12u);  // M and b at T0, with their U
}

// PX4's TC_M parameters through PX4's own formula: TemperatureCompensation.cpp
// calc_thermal_offsets_3D (dT = clip(T, TMIN, TMAX) - TREF, X0 + X1 dT + X2 dT^2 + X3 dT^3) and
// src/lib/sensor_calibration/Magnetometer.cpp Correct() (scale * (raw - thermal_offset -
// offset), raw in gauss, rotation after): the offsets' polynomial exactly as rig's (float
// parameters), the scale's tempco left out and said so.
TEST_P(ThermalExport, Px4sThermalParametersGiveRigsOffsetsThroughPx4sFormula) {
  const ExportText px4 = exported(ExportFormat::kPx4);
  std::map<std::string, double> p;
  std::istringstream lines(px4.text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string vehicle, component, name;
    double value = 0;
    f >> vehicle >> component >> name >> value;
    p[name] = value;
  }
  ASSERT_EQ(p.at("TC_M_ENABLE"), 1.0);
  EXPECT_EQ(p.count("TC_M0_ID"), 0u);  // rig cannot know the device id: said in a warning
  const solver::ThermalFit& fit = report_.fit.result.thermal->fit;
  const char axes[3] = {'X', 'Y', 'Z'};
  Eigen::Matrix3d scale;
  solver::Vec3 offset;
  for (int i = 0; i < 3; ++i) {
    offset(i) = p.at(std::string("CAL_MAG0_") + axes[i] + "OFF");
    scale(i, i) = p.at(std::string("CAL_MAG0_") + axes[i] + "SCALE");
  }
  const solver::Vec3 odiag(p.at("CAL_MAG0_XODIAG"), p.at("CAL_MAG0_YODIAG"),
                           p.at("CAL_MAG0_ZODIAG"));
  scale(0, 1) = scale(1, 0) = odiag(0);
  scale(0, 2) = scale(2, 0) = odiag(1);
  scale(1, 2) = scale(2, 1) = odiag(2);
  const solver::Vec3 field(-17811.0, 24485.0, 35504.0);
  for (double t = -20.0; t <= 60.0; t += 10.0) {
    const double clipped = std::clamp(t, p.at("TC_M0_TMIN"), p.at("TC_M0_TMAX"));
    const double dt = clipped - p.at("TC_M0_TREF");
    solver::Vec3 thermal_offset;
    for (int i = 0; i < 3; ++i) {
      const std::string a = "_" + std::to_string(i);
      thermal_offset(i) = p.at("TC_M0_X0" + a) + p.at("TC_M0_X1" + a) * dt +
                          p.at("TC_M0_X2" + a) * dt * dt + p.at("TC_M0_X3" + a) * dt * dt * dt;
    }
    const solver::Vec3 raw_nT = fit.a_at(clipped) * field + fit.b_at(clipped);
    const solver::Vec3 px4_G = scale * (raw_nT / 1e5 - thermal_offset - offset);
    // rig's offsets, and its scale at T0 (PX4 has no scale tempco): |M (Fm - b(T))|.
    const double without_scale_tempco =
        (report_.fit.result.M * (raw_nT - fit.b_at(clipped))).norm();
    EXPECT_NEAR(1e5 * px4_G.norm(), without_scale_tempco, 0.5) << t;  // float parameters
    // Against rig's full correction: off by the scale's tempco alone, which grows away from T0.
    const double rig_nT = fit.correct(raw_nT, clipped).norm();
    const double bound = fit.s1.cwiseAbs().maxCoeff() * std::abs(dt) * field.norm();
    EXPECT_LE(std::abs(without_scale_tempco - rig_nT), bound + 0.5) << t;
    if (std::abs(dt) >= 40) {
      EXPECT_GT(std::abs(without_scale_tempco - rig_nT), 3.0) << t;
    }
  }
  bool id_warned = false, scale_warned = false;
  for (const auto& w : px4.warnings) {
    id_warned = id_warned || w.find("TC_M0_ID is not written") != std::string::npos;
    scale_warned = scale_warned || w.find("PX4 has no scale tempco") != std::string::npos;
  }
  EXPECT_TRUE(id_warned && scale_warned);
}

// The report's coefficients against temperature (issue 31, item 4): the offsets' change from
// T0 is the truth's o1 dT within its U at the range's ends, and the HTML plots them.
TEST_P(ThermalExport, TheReportGivesEachCoefficientAgainstTemperatureWithItsUncertainty) {
  const auto rows = thermal_rows(report_.fit.result);
  ASSERT_GE(rows.size(), 9u);  // -20 .. 60 every 10 C, and the range's ends
  const drivers::MagneticTruth truth = thermal_truth(false);
  int fitted = 0;
  for (const auto& row : rows) {
    fitted += row.fitted_point ? 1 : 0;
    EXPECT_EQ(row.fitted_point, row.holdout_rms_nT.has_value()) << row.temperature_c;
    const double dt = row.temperature_c - 20.0;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(std::abs(row.offset_nT(i) - truth.offset_tempco_nt_c(i) * dt),
                2.0 * row.offset_u_nT(i) + 1e-9)
          << row.temperature_c << " axis " << i;
      EXPECT_LT(std::abs(row.scale_ppm(i) - 1e6 * truth.scale_tempco_per_c(i) * dt),
                2.0 * row.scale_u_ppm(i) + 1e-9)
          << row.temperature_c << " axis " << i;
    }
    if (std::abs(dt) > 30) {
      EXPECT_GT(row.offset_u_nT(0), 0.0);
    }
  }
  EXPECT_EQ(fitted, 3);
  EXPECT_TRUE(thermal_rows(solver::FitResult{}).empty());
  const std::string html = render_report_html(report_, store_, std::nullopt, "test");
  EXPECT_NE(html.find("<h2>Across temperature</h2>"), std::string::npos);
  EXPECT_NE(html.find("Offsets against temperature"), std::string::npos);
  EXPECT_NE(html.find("x at 60.0 C: "), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Models, ThermalExport, ::testing::Values("attitude", "scalar"));

}  // namespace
}  // namespace rig::app::testing
