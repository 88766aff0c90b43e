// The fit models beyond the paired fit (docs/calibration-models.md) through the real `rig`:
// the attitude model on the paper's Table 1, the composed correction, plane scans, refusals.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;
using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kRad = std::numbers::pi / 180.0;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Vector3d vec(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

struct PaperRow {
  double phi = 0, gamma = 0, theta = 0;
  Vector3d ref;
};

// tests/data/paper-table1.csv, parsed here rather than by rig.
std::vector<PaperRow> paper_rows() {
  std::istringstream lines(read_text(kData + "/paper-table1.csv"));
  std::string line;
  std::getline(lines, line);  // header: label,set,phi,gamma,theta,ref_x..z,meas_x..z
  std::vector<PaperRow> rows;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::istringstream fields(line);
    std::string field;
    for (int i = 0; std::getline(fields, field, ','); ++i)
      if (i >= 2) v.push_back(std::strtod(field.c_str(), nullptr));
    rows.push_back({v[0], v[1], v[2], {v[3], v[4], v[5]}});
  }
  return rows;
}

// Chain +z,-x,+y: R = Rz(phi) Rx(-gamma) Ry(theta), sensor frame -> table frame.
Matrix3d paper_rotation(const PaperRow& r) {
  return (AngleAxisd(r.phi * kRad, Vector3d::UnitZ()) *
          AngleAxisd(-r.gamma * kRad, Vector3d::UnitX()) *
          AngleAxisd(r.theta * kRad, Vector3d::UnitY()))
      .toRotationMatrix();
}

TEST_F(RigCommand, AttitudeModelOnThePaperEstimatesTheLabFieldThroughItsChain) {
  import_paper();
  const json report =
      rig_json({"fit", "1", "--model", "attitude", "--lab-field-from", "1", "--chain", "+z,-x,+y"});
  const json& r = report["result"];
  EXPECT_EQ(r["model"], "attitude");
  const json& estimate = r["lab_field_estimate"];
  EXPECT_GT(estimate["rms_residual_nT"].get<double>(), 100.0);
  EXPECT_LT(estimate["rms_residual_nT"].get<double>(), 300.0);  // documented 230.7
  EXPECT_NEAR(r["fit_set"]["after"]["rms"].get<double>(), 166.4, 1.0);

  const auto rows = paper_rows();
  ASSERT_EQ(rows.size(), 8u);
  Vector3d mean = Vector3d::Zero();
  for (const auto& row : rows) mean += paper_rotation(row) * row.ref;
  mean /= static_cast<double>(rows.size());
  const Vector3d field = vec(estimate["lab_field"]["field_nT"]);
  EXPECT_LT((field - mean).norm(), 1e-6) << field.transpose() << " vs " << mean.transpose();
  double sum_sq = 0;
  for (const auto& row : rows) sum_sq += (paper_rotation(row) * row.ref - mean).squaredNorm();
  EXPECT_NEAR(estimate["rms_residual_nT"].get<double>(), std::sqrt(sum_sq / 8), 1e-6);
  EXPECT_EQ(vec(r["attitude"]["lab_field"]["field_nT"]), field);
  EXPECT_EQ(r["attitude"]["chain"], "+z,-x,+y");

  const ProcessResult text =
      rig({"fit", "1", "--model", "attitude", "--lab-field-from", "1", "--chain", "+z,-x,+y"});
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* part : {"Lab field", "How well the attitudes explain", "Kinematic chain +z,-x,+y"})
    EXPECT_TRUE(contains(text.out, part)) << "missing '" << part << "' in\n" << text.out;
}

TEST_F(RigCommand, AttitudeModelOnAnImportNeedsItsChainAndThroughTheUsualOneScattersWidely) {
  import_paper();
  // An import has no rig profile: the shipped profile's chain is another rig's fact.
  const ProcessResult refused = rig({"fit", "1", "--model", "attitude", "--lab-field-from", "1"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_TRUE(contains(refused.err, "give --chain")) << refused.err;
  const json r = rig_json({"fit", "1", "--model", "attitude", "--lab-field-from", "1", "--chain",
                           "+z,+x,+y"})["result"];
  EXPECT_GT(r["lab_field_estimate"]["rms_residual_nT"].get<double>(), 10000.0);  // 14401.1
  EXPECT_EQ(r["attitude"]["chain"], "+z,+x,+y");
}

TEST_F(RigCommand, ComposedCorrectionIsWhatTheExportDeploys) {
  import_paper();
  const json report = rig_json(
      {"fit", "1", "--compose", "attitude", "--lab-field-from", "1", "--chain", "+z,-x,+y"});
  const json& r = report["result"];
  const json& c = r["composition"];
  ASSERT_EQ(c["stages"].size(), 4u);
  const char* names[] = {"raw", "sensor", "carrier", "composed"};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(c["stages"][i]["name"], names[i]);
  EXPECT_EQ(c["sensor_model"], "attitude");

  const json e = rig_json({"export", "1", "--format", "json"});
  EXPECT_EQ(e["correction"]["M"], c["M"]);
  EXPECT_EQ(e["correction"]["b"], c["b"]);
  EXPECT_EQ(e["composition"]["carrier_correction"]["M"], r["M"]);
  EXPECT_EQ(e["composition"]["carrier_correction"]["b"], r["b"]);
  EXPECT_EQ(e["composition"]["sensor_correction"]["M"], c["sensor_M"]);
  EXPECT_NE(e["correction"]["M"], r["M"]);  // the composition changed something

  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const ProcessResult csv = rig({"export", "1", "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  char expected[64];
  std::snprintf(expected, sizeof expected, "\nM11,%.17g\n", c["M"][0][0].get<double>());
  EXPECT_TRUE(contains(csv.out, expected)) << expected << " not in\n" << csv.out;

  const ProcessResult text = rig({"report", "1"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "One correction for the deployed sensor")) << text.out;
}

TEST_F(RigCommand, GivenLabFieldIsStoredWithTheFit) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1", "--model", "attitude", "--lab-field", "-17880.5,24322.25,35641",
                 "--chain", "+z,-x,+y"})
                .status,
            0);
  const json stored = rig_json({"report", "1"})["options"]["lab_field"];
  EXPECT_EQ(stored["source"], "--lab-field");
  EXPECT_EQ(stored["field_nT"], json({-17880.5, 24322.25, 35641.0}));
  EXPECT_EQ(stored["std_error_nT"], json({0.0, 0.0, 0.0}));
}

// A copy of the shipped profile without its [site] table.
std::string profile_without_site(const TempDir& dir) {
  std::istringstream in(read_text(kData + "/../../drivers/profiles/default.toml"));
  std::string line, out;
  bool skip = false;
  while (std::getline(in, line)) {
    if (line.starts_with("[")) skip = line.starts_with("[site]");
    if (!skip) out += line + '\n';
  }
  const auto file = dir / "no-site.toml";
  write_text(file, out);
  return file.string();
}

struct Refusal {
  std::vector<std::string> args;
  std::string message;  // part of stderr ("" for a CLI11 usage error: any message)
};

TEST_F(RigCommand, FitRefusesWhatItCannotDoWithExitTwo) {
  import_paper();
  const std::string no_site = profile_without_site(dir_);
  const std::vector<Refusal> refusals = {
      // An import borrows neither the chain nor the lab field of a profile, shipped or given.
      {{"--rig", no_site, "fit", "1", "--model", "attitude"}, "was imported"},
      {{"fit", "1", "--model", "attitude", "--chain", "+z,+x,+y"}, "no lab field comes with it"},
      {{"fit", "1", "--orthogonality-from", "1"}, "no orthogonality fit"},
      {{"fit", "1", "--model", "orthogonality"}, "plane-scan"},
      {{"fit", "1", "--model", "attitude", "--lab-field", "1,2"}, "--lab-field"},
      {{"fit", "1", "--model", "attitude", "--lab-field", "1,2,3,4"}, "--lab-field"},
      {{"fit", "1", "--model", "attitude", "--chain", "+q,+x,+y"}, "--chain"},
      {{"fit", "1", "--model", "attitude", "--chain", "+z,-x"}, "--chain"},
      {{"fit", "1", "--model", "attitude", "--lab-field", "1,2,3", "--lab-field-from", "1"},
       "excludes"},
      {{"fit", "1", "--model", "attitude", "--lab-field-from", "9", "--chain", "+z,+x,+y"}, "9"},
      {{"fit", "1", "--model", "attitude", "--lab-field", "1,2,3", "--chain", "+z,+x,+y",
        "--phase", "nope"},
       "phase 'nope'"},
      {{"fit", "1", "--model", "attitude", "--chain", "+z,+z,+y"}, "--chain"},
      // Options the chosen model would ignore.
      {{"fit", "1", "--model", "affine", "--lab-field", "1,2,3"}, "--lab-field is used only"},
      {{"fit", "1", "--chain", "+z,-x,+y"}, "--chain is used only"},
      {{"fit", "1", "--phase", "carrier"}, "--phase is used only"},
      {{"fit", "1", "--model", "scalar", "--orthogonality-from", "1"},
       "--orthogonality-from is used only"},
  };
  for (const Refusal& refusal : refusals) {
    const ProcessResult r = rig(refusal.args);
    std::string command;
    for (const auto& a : refusal.args) command += a + ' ';
    EXPECT_EQ(r.status, 2) << command << "\n" << r.out << r.err;
    EXPECT_TRUE(contains(r.err, refusal.message)) << command << ": '" << refusal.message
                                                  << "' not in\n" << r.err;
  }
  EXPECT_EQ(rig_json({"sessions"})["sessions"][0]["latest_fit"], nullptr);  // nothing stored
}

// --- plane scans ---

// Convention of solver/include/rig/solver/orthogonality.h: row i is sensor axis i.
Matrix3d non_orthogonality(double a_deg, double b_deg, double c_deg) {
  const double sa = std::sin(a_deg * kRad), sb = std::sin(b_deg * kRad), sc = std::sin(c_deg * kRad);
  Matrix3d c;
  c << 1, 0, 0, sa, std::cos(a_deg * kRad), 0, sb, sc, std::sqrt(1 - sb * sb - sc * sc);
  return c;
}

constexpr double kAngles[3] = {0.2, -0.1, 0.3};  // a, b, c in degrees

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Plane scans about x, y, z (30 degree steps, forward and back) on the default chain, as
// procedures/include/rig/procedures/plane_scan.h moves them: z by (phi, 0, 0), x by
// (phi, 0, 90), y by (phi, 90, 0). Readings m = diag(s) C R^T B + o, noise-free; the reference
// columns get `reference(m, f)`.
template <typename Reference>
std::string plane_scan_csv(Reference reference) {
  const Vector3d lab(20000, 5000, 40000);
  const Matrix3d c = non_orthogonality(kAngles[0], kAngles[1], kAngles[2]);
  const Vector3d scale(1.01, 0.99, 1.02), offset(120, -80, 45);
  std::string csv = "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
  for (const char axis : {'x', 'y', 'z'}) {
    const double gamma = axis == 'y' ? 90 : 0, theta = axis == 'x' ? 90 : 0;
    std::vector<std::pair<int, bool>> points;
    for (int phi = 0; phi <= 360; phi += 30) points.push_back({phi, false});
    for (int phi = 330; phi >= 0; phi -= 30) points.push_back({phi, true});
    for (const auto& [phi, backward] : points) {
      const Matrix3d r = (AngleAxisd(phi * kRad, Vector3d::UnitZ()) *
                          AngleAxisd(gamma * kRad, Vector3d::UnitX()) *
                          AngleAxisd(theta * kRad, Vector3d::UnitY()))
                             .toRotationMatrix();
      const Vector3d f = r.transpose() * lab;
      const Vector3d m = scale.asDiagonal() * (c * f) + offset;
      const Vector3d ref = reference(m, f);
      char label[32];
      std::snprintf(label, sizeof label, "scan-%c-%c%03d", axis, backward ? 'b' : 'f', phi);
      csv += std::string(label) + ",fit," + std::to_string(phi) + "," + number(gamma) + "," +
             number(theta);
      for (int i = 0; i < 3; ++i) csv += "," + number(ref(i));
      for (int i = 0; i < 3; ++i) csv += "," + number(m(i));
      csv += "\n";
    }
  }
  return csv;
}

class PlaneScanCommand : public RigCommand {
 protected:
  // Imports the plane-scans CSV as session 1.
  template <typename Reference>
  void import_scans(Reference reference) {
    const auto file = dir_ / "scans.csv";
    write_text(file, plane_scan_csv(reference));
    const ProcessResult r = rig({"import", file.string()});
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

const auto kSameAsMeasured = [](const Vector3d& m, const Vector3d&) { return m; };
const auto kIdealSensor = [](const Vector3d&, const Vector3d& f) { return f; };

TEST_F(PlaneScanCommand, OrthogonalityFitRecoversTheAnglesOfNoiseFreeScans) {
  import_scans(kSameAsMeasured);
  const json r = rig_json({"fit", "1", "--model", "orthogonality"})["result"];
  EXPECT_EQ(r["model"], "orthogonality");
  const json& o = r["orthogonality"];
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(o["angles_deg"][i].get<double>(), kAngles[i], 1e-6) << i;
  const Matrix3d c = non_orthogonality(kAngles[0], kAngles[1], kAngles[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(o["C"][i][j].get<double>(), c(i, j), 1e-9);
  // One sample per scan point: 13 forward + 12 back per scan, and 12 back/forward pairs.
  ASSERT_EQ(o["scans"].size(), 3u);
  for (const json& scan : o["scans"]) {
    for (const json& channel : scan["channels"]) EXPECT_EQ(channel["n"], 25) << scan.dump();
    EXPECT_EQ(scan["hysteresis"]["pairs"], 12);
    EXPECT_LT(scan["hysteresis"]["max_abs_all_nT"].get<double>(), 1e-6);
  }
}

// An import stores every row twice, as a reference and a carrier step with the same label. The
// plane-scan fit takes one phase (default: the reference, the sensor without the carrier;
// `--phase` for another), never a mix of both in one sinusoid. Here the reference readings are
// an ideal sensor's, so the default fit finds orthogonal axes and the carrier phase the angles.
TEST_F(PlaneScanCommand, OrthogonalityFitTakesOnePhaseOfAnImport) {
  import_scans(kIdealSensor);
  const json reference = rig_json({"fit", "1", "--model", "orthogonality"})["result"];
  const json carrier =
      rig_json({"fit", "1", "--model", "orthogonality", "--phase", "carrier"})["result"];
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(reference["orthogonality"]["angles_deg"][i].get<double>(), 0.0, 1e-6) << i;
    EXPECT_NEAR(carrier["orthogonality"]["angles_deg"][i].get<double>(), kAngles[i], 1e-6) << i;
  }
  for (const json* r : {&reference, &carrier}) {
    for (const json& scan : (*r)["orthogonality"]["scans"]) {
      EXPECT_EQ(scan["channels"][0]["n"], 25);
      EXPECT_EQ(scan["hysteresis"]["pairs"], 12);
      EXPECT_LT(scan["hysteresis"]["max_abs_all_nT"].get<double>(), 1e-6) << scan["hysteresis"];
    }
  }
  const ProcessResult none = rig({"fit", "1", "--model", "orthogonality", "--phase", "other"});
  EXPECT_EQ(none.status, 2);
  EXPECT_TRUE(contains(none.err, "phase 'other'")) << none.err;
}

TEST_F(PlaneScanCommand, OrthogonalityFitExportsCButNoCorrection) {
  import_scans(kSameAsMeasured);
  const ProcessResult fitted = rig({"fit", "1", "--model", "orthogonality"});
  ASSERT_EQ(fitted.status, 0) << fitted.err;
  for (const char* part : {"'", "Hysteresis", "Non-orthogonality angles"})
    EXPECT_TRUE(contains(fitted.out, part)) << "missing '" << part << "' in\n" << fitted.out;

  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  for (const char* format : {"csv", "c-header"}) {
    const ProcessResult r = rig({"export", "1", "--format", format});
    EXPECT_EQ(r.status, 2) << format;
    EXPECT_TRUE(contains(r.err, "orthogonality fit")) << r.err;
  }
  const json e = rig_json({"export", "1", "--format", "json"});
  EXPECT_EQ(e["fit"]["model"], "orthogonality");
  EXPECT_FALSE(e.contains("correction"));
  EXPECT_FALSE(e.contains("model"));
  ASSERT_TRUE(e.contains("orthogonality"));
  EXPECT_NEAR(e["orthogonality"]["C"][1][0].get<double>(), std::sin(kAngles[0] * kRad), 1e-9);
}

TEST_F(PlaneScanCommand, OrthogonalityFromAScanSessionEntersThePaperDecomposition) {
  import_scans(kSameAsMeasured);
  const json scan = rig_json({"fit", "1", "--model", "orthogonality"});
  import_paper();  // session 2
  const json r = rig_json({"fit", "2", "--orthogonality-from", "1"});
  EXPECT_EQ(r["result"]["decomposition"]["C"], scan["result"]["orthogonality"]["C"]);
  EXPECT_EQ(r["options"]["orthogonality_source"], "session 1 fit 1");
  bool warned = false;
  for (const auto& w : r["result"]["warnings"]) warned |= contains(w.get<std::string>(), "K = A C^-1");
  EXPECT_TRUE(warned) << r["result"]["warnings"];
}

TEST_F(PlaneScanCommand, ComposeAppliesOnlyToTheAffineFit) {
  import_scans(kSameAsMeasured);  // 75 readings: enough for the scalar model
  const ProcessResult r = rig(
      {"fit", "1", "--compose", "scalar", "--model", "scalar", "--lab-field", "20000,5000,40000"});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "--compose applies")) << r.err;
}

// Known bugs (reported, not fixed here): enable when rig/ is fixed.

// `--compose` with `--model attitude` exits 0 and stores a fit without a composition: the
// attitude branch of fit_session() never looks at request.compose.
TEST_F(RigCommand, ComposeWithTheAttitudeModelIsRefused) {
  import_paper();
  const ProcessResult r = rig({"fit", "1", "--model", "attitude", "--compose", "attitude",
                               "--lab-field-from", "1", "--chain", "+z,-x,+y"});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "--compose applies")) << r.err;
}

// parse_chain() splits with getline, which yields no empty last field: "+z,-x,+y," passes.
TEST_F(RigCommand, ChainWithATrailingCommaIsRefused) {
  import_paper();
  const ProcessResult r = rig({"fit", "1", "--model", "attitude", "--chain", "+z,-x,+y,"});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "--chain")) << r.err;
}

}  // namespace
}  // namespace rig::testing
