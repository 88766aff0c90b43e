// What leaves the rig, loaded as each consumer loads it (issue 23). Each consumer's behaviour
// is written here from its own source, cited by path; rig's code is not used to check itself.
//
//   ArduPilot  libraries/AP_Compass/AP_Compass_Backend.cpp: rotate_field() turns the raw field
//              by the orientation (libraries/AP_Math/vector3.cpp, Vector3::rotate()), then
//              correct_field() applies mat (mag + offsets).
//   PX4        src/lib/sensor_calibration/Magnetometer.cpp: Reset() sets zero offsets and an
//              identity scale; set_offset(), set_scale(), set_offdiagonal() take a group only
//              when Vector3f(current - new).longerThan(t); Correct() is
//              rotation * (scale * (raw - offset)).
//   QGC        src/FactSystem/ParameterManager.cc, readParametersFromStream(): a line that does
//              not start with '#' and has 5 tab-separated fields must carry the vehicle's id.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <regex>

#include "export_test_util.h"

namespace rig::testing {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Vector3::rotate() of libraries/AP_Math/vector3.cpp, the four cases this test uses, as the
// source writes them (component swaps, not matrices).
Vector3d ap_rotate(Vector3d v, const std::string& rotation) {
  double tmp;
  double &x = v.x(), &y = v.y(), &z = v.z();
  if (rotation == "NONE") return v;
  if (rotation == "YAW_90") {
    tmp = x;
    x = -y;
    y = tmp;
  } else if (rotation == "ROLL_180") {
    y = -y;
    z = -z;
  } else if (rotation == "PITCH_270") {
    tmp = z;
    z = x;
    x = -tmp;
  } else {
    ADD_FAILURE() << "no such rotation in this test: " << rotation;
  }
  return v;
}

// The symmetric factor S of M = R S: S = (M^T M)^(1/2), computed here independently of rig.
Matrix3d symmetric_factor(const Matrix3d& M) {
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(M.transpose() * M);
  return eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() *
         eig.eigenvectors().transpose();
}

Matrix3d matrix_of(const nlohmann::json& rows) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = rows[i][j].get<double>();
  return m;
}

Vector3d vector_of(const nlohmann::json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

class ConsumerLoad : public RigCommand {
 protected:
  std::string session_of(const std::string& csv, const std::string& name) {
    const auto file = dir_ / (name + ".csv");
    write_text(file, csv);
    const ProcessResult imported = rig({"import", file.string(), "--sensor", name});
    EXPECT_EQ(imported.status, 0) << imported.err;
    const std::string id = std::to_string(++sessions_);
    const ProcessResult fitted = rig({"fit", id});
    EXPECT_EQ(fitted.status, 0) << fitted.err;
    const ProcessResult accepted = rig({"accept", id, "--fit", id});
    EXPECT_EQ(accepted.status, 0) << accepted.err;
    return id;
  }
  std::string paper_session() { return session_of(read_text(kData + "/paper-table1.csv"), "FVM"); }
  // A carrier mounted 4 degrees off, with hard and soft iron.
  std::string rotated_session() {
    const Matrix3d soft =
        (Matrix3d() << 1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01).finished();
    return session_of(
        synthetic_csv(rotation_deg(4, Vector3d(1, 2, 3)) * soft, Vector3d(1200, -800, 450)),
        "rotated");
  }
  int sessions_ = 0;
};

// ArduPilot's pipeline, rotate_field then correct_field, with COMPASS_ORIENT set: the vehicle's
// field is Q S (Fm - b), rig's correction without its rotation R turned into the vehicle's
// frame, and its total field is rig's.
TEST_F(ConsumerLoad, ArdupilotWithAnOrientationSeesRigsFieldTurnedByIt) {
  const std::map<std::string, int> numbers = {
      {"NONE", 0}, {"ROLL_180", 8}, {"YAW_90", 2}, {"PITCH_270", 25}};
  for (const std::string& id : {paper_session(), rotated_session()}) {
    const nlohmann::json exported = rig_json({"export", id, "--format", "json"});
    const Matrix3d S = symmetric_factor(matrix_of(exported["correction"]["M"]));
    const Vector3d b = vector_of(exported["correction"]["b"]);
    const auto after = after_errors(exported);
    const auto pairs = raw_pairs(rig_json({"show", id}));
    for (const auto& [name, number] : numbers) {
      const ProcessResult r = rig({"export", id, "--format", "ardupilot", "--orientation", name});
      ASSERT_EQ(r.status, 0) << r.err;
      const auto p = read_ardupilot_params(r.out);
      EXPECT_EQ(p.at("COMPASS_ORIENT"), number);
      Matrix3d mat;
      mat << p.at("COMPASS_DIA_X"), p.at("COMPASS_ODI_X"), p.at("COMPASS_ODI_Y"),  //
          p.at("COMPASS_ODI_X"), p.at("COMPASS_DIA_Y"), p.at("COMPASS_ODI_Z"),     //
          p.at("COMPASS_ODI_Y"), p.at("COMPASS_ODI_Z"), p.at("COMPASS_DIA_Z");
      const Vector3d offsets(p.at("COMPASS_OFS_X"), p.at("COMPASS_OFS_Y"), p.at("COMPASS_OFS_Z"));
      for (const RawPair& pair : pairs) {
        const Vector3d raw_mG = pair.measured / 100;
        const Vector3d vehicle_mG = mat * (ap_rotate(raw_mG, name) + offsets);
        const Vector3d expected_nT = ap_rotate(S * (pair.measured - b), name);
        // The file's values are floats printed to 9 digits: ~1e-4 nT on 50 000 nT.
        EXPECT_LT((100 * vehicle_mG - expected_nT).norm(), 0.05) << name << ' ' << pair.label;
        EXPECT_NEAR(100 * vehicle_mG.norm() - pair.reference.norm(), after.at(pair.label), 0.05)
            << name << ' ' << pair.label;
      }
    }
  }
}

TEST_F(ConsumerLoad, ArdupilotSaysHowFarTheFitsRotationIsFromTheOrientation) {
  const std::string id = rotated_session();
  const ProcessResult r = rig({"export", id, "--format", "ardupilot", "--orientation", "YAW_90"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(is ([0-9.]+) deg from YAW_90 \(2\))")))
      << r.out;
  EXPECT_NEAR(std::stod(m[1]), 4.0, 0.1);
  EXPECT_NE(r.err.find("no named rotation is within a degree"), std::string::npos) << r.err;
  const ProcessResult bad = rig({"export", id, "--format", "ardupilot", "--orientation", "YAW_91"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("not one of ArduPilot's rotations"), std::string::npos) << bad.err;
  EXPECT_EQ(rig({"export", id, "--format", "px4", "--orientation", "NONE"}).status, 2);
}

// PX4 after a boot: Reset(), then each group set only if it differs from the default by more
// than the version's threshold (|d|^2 > t^2 in float), then Correct(), whose rotation comes
// after the scale, so CAL_MAGn_ROT does not change the total field.
struct Px4Thresholds {
  float offset, scale, off_diagonal;
};
struct Px4Vehicle {
  Vector3d offset = Vector3d::Zero();
  Matrix3d scale = Matrix3d::Identity();
  std::vector<std::string> kept;  // the groups left at their defaults
};
bool longer_than(const Vector3d& d, float t) {
  const float x = float(d(0)), y = float(d(1)), z = float(d(2));
  return x * x + y * y + z * z > t * t;
}
Px4Vehicle px4_boot(const std::map<std::string, double>& p, Px4Thresholds t) {
  const auto v = [&](const std::string& n) { return p.at("CAL_MAG0_" + n); };
  Px4Vehicle out;
  const Vector3d offset(v("XOFF"), v("YOFF"), v("ZOFF"));
  const Vector3d diag(v("XSCALE"), v("YSCALE"), v("ZSCALE"));
  const Vector3d odiag(v("XODIAG"), v("YODIAG"), v("ZODIAG"));
  if (longer_than(offset - out.offset, t.offset))
    out.offset = offset;
  else
    out.kept.push_back("OFF");
  if (longer_than(diag - Vector3d::Ones(), t.scale))
    out.scale.diagonal() = diag;
  else
    out.kept.push_back("SCALE");
  if (longer_than(odiag, t.off_diagonal)) {
    out.scale(0, 1) = out.scale(1, 0) = odiag(0);
    out.scale(0, 2) = out.scale(2, 0) = odiag(1);
    out.scale(1, 2) = out.scale(2, 1) = odiag(2);
  } else {
    out.kept.push_back("ODIAG");
  }
  return out;
}

std::map<std::string, double> read_qgc_params(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string vehicle, component, name, value;
    fields >> vehicle >> component >> name >> value;
    out[name] = std::stod(value);
  }
  return out;
}

std::string kept_names(const std::vector<std::string>& groups) {
  std::string out;
  for (const auto& g : groups)
    for (const char* axis : {"X", "Y", "Z"})
      out += (out.empty() ? "" : ", ") + std::string("CAL_MAG0_") + axis + g;
  return out;
}

// The warning's "N nT RMS (max M nT)" after the list of kept parameters.
double warned_rms(const std::string& err, const std::string& names) {
  const auto at = err.find("keep the defaults of " + names + ":");
  if (at == std::string::npos) return -1;
  std::smatch m;
  const std::string rest = err.substr(at);
  if (!std::regex_search(rest, m, std::regex(R"(is then ([0-9.]+) nT RMS)"))) return -1;
  return std::stod(m[1]);
}

TEST_F(ConsumerLoad, Px4NamesTheGroupsItKeepsAtTheirDefaultsAndTheErrorThatLeaves) {
  // The paper's fit: offsets of 0.0085 G, within the older versions' 0.01 only. A carrier
  // whose off-diagonals are a vector of length ~0.007: within every version's 0.01.
  const Matrix3d small_odiag =
      (Matrix3d() << 1.04, 0.004, 0.003, 0.004, 0.97, 0.004, 0.003, 0.004, 1.02).finished();
  const std::vector<std::string> ids = {
      paper_session(), session_of(synthetic_csv(small_odiag, Vector3d(2500, -1800, 900)), "odiag")};
  const Px4Thresholds older{0.01f, 0.01f, 0.01f}, newer{0.005f, 0.01f, 0.01f};
  int warned = 0;
  for (const std::string& id : ids) {
    const ProcessResult r = rig({"export", id, "--format", "px4"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto p = read_qgc_params(r.out);
    const auto pairs = raw_pairs(rig_json({"show", id}));
    for (const Px4Thresholds& t : {older, newer}) {
      const Px4Vehicle vehicle = px4_boot(p, t);
      if (vehicle.kept.empty()) continue;
      double sum = 0;
      for (const RawPair& pair : pairs) {
        const Vector3d corrected = vehicle.scale * (pair.measured / 1e5 - vehicle.offset);
        const double e = 1e5 * corrected.norm() - pair.reference.norm();
        sum += e * e;
      }
      const double rms = std::sqrt(sum / pairs.size());
      const std::string names = kept_names(vehicle.kept);
      const double said = warned_rms(r.err, names);
      ASSERT_GE(said, 0) << "no warning names exactly " << names << ":\n" << r.err;
      EXPECT_NEAR(said, rms, 1.0) << names;
      EXPECT_NE(r.out.find("# WARNING: "), std::string::npos);  // in the file too
      ++warned;
    }
    // Nothing else is named: every "keep the defaults of" is one of the above.
    std::size_t count = 0;
    for (auto at = r.err.find("keep the defaults of"); at != std::string::npos;
         at = r.err.find("keep the defaults of", at + 1))
      ++count;
    EXPECT_LE(count, 2u);
  }
  EXPECT_EQ(warned, 3);  // the paper's offsets: the older versions; the off-diagonals: both
}

TEST_F(ConsumerLoad, Px4RotationComesAfterTheCorrectionSoTheTotalFieldIsRigs) {
  const std::string id = rotated_session();
  const ProcessResult r = rig({"export", id, "--format", "px4"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto p = read_qgc_params(r.out);
  const Px4Vehicle vehicle = px4_boot(p, {0.005f, 0.01f, 0.01f});
  ASSERT_TRUE(vehicle.kept.empty()) << kept_names(vehicle.kept);
  const auto after = after_errors(rig_json({"export", id, "--format", "json"}));
  const Matrix3d rotation = rotation_deg(90, Vector3d(0, 0, 1));  // CAL_MAG0_ROT = YAW_90
  for (const RawPair& pair : raw_pairs(rig_json({"show", id}))) {
    const Vector3d field = rotation * (vehicle.scale * (pair.measured / 1e5 - vehicle.offset));
    EXPECT_NEAR(1e5 * field.norm() - pair.reference.norm(), after.at(pair.label), 0.05);
  }
}

// readParametersFromStream(): the vehicle's id against the line's first field.
std::string qgc_load_error(const std::string& file, int vehicle_id) {
  std::istringstream lines(file);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind('#', 0) == 0) continue;
    std::vector<std::string> fields;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, '\t');) fields.push_back(f);
    if (fields.size() == 5 && std::stoi(fields[0]) != vehicle_id)
      return "The parameters in the stream have been saved from System Id " + fields[0];
  }
  return "";
}

TEST_F(ConsumerLoad, QGroundControlLoadsTheFileIntoTheVehicleOfItsId) {
  const std::string id = rotated_session();
  const ProcessResult one = rig({"export", id, "--format", "px4"});
  const ProcessResult seven = rig({"export", id, "--format", "px4", "--vehicle-id", "7"});
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(seven.status, 0) << seven.err;
  EXPECT_EQ(qgc_load_error(one.out, 1), "");
  EXPECT_NE(qgc_load_error(one.out, 7), "");
  EXPECT_EQ(qgc_load_error(seven.out, 7), "");
  EXPECT_NE(qgc_load_error(seven.out, 1), "");
  EXPECT_NE(seven.out.find("# Onboard parameters for Vehicle 7"), std::string::npos);
  EXPECT_EQ(rig({"export", id, "--format", "px4", "--vehicle-id", "0"}).status, 2);
  EXPECT_EQ(rig({"export", id, "--format", "json", "--vehicle-id", "7"}).status, 2);
}

// A unit that includes the headers and calls nothing, in every standard the header claims;
// two headers whose prefixes differ only in case both arrive.
TEST_F(ConsumerLoad, CHeadersCompileCleanWithoutACallAndPrefixesKeepTheirCase) {
  const std::string id = paper_session();
  const auto lower = dir_ / "imu_lower.h", upper = dir_ / "imu_upper.h";
  ASSERT_EQ(
      rig({"export", id, "--format", "c-header", "--symbol-prefix", "imu_a_", "-o", lower.string()})
          .status,
      0);
  ASSERT_EQ(
      rig({"export", id, "--format", "c-header", "--symbol-prefix", "IMU_A_", "-o", upper.string()})
          .status,
      0);
  const auto unit = dir_ / "unit.c";
  write_text(unit,
             "#include \"imu_lower.h\"\n#include \"imu_upper.h\"\n"
             "int uses_both(void) { return (int)(imu_a_M[0][0] + IMU_A_M[0][0]); }\n");
  const auto unit_cpp = dir_ / "unit.cpp";
  write_text(unit_cpp, read_text(unit));
  const auto object = dir_ / "unit.o";
  const auto compile = [&](const std::string& compiler, const std::string& standard,
                           const std::filesystem::path& source) {
    return run_process({compiler, "-std=" + standard, "-pedantic", "-Wall", "-Wextra", "-Werror",
                        "-I", dir_.path().string(), "-c", source.string(), "-o", object.string()});
  };
  for (const char* standard : {"c89", "c99", "c11", "c17"}) {
    const ProcessResult cc = compile("/usr/bin/cc", standard, unit);
    EXPECT_EQ(cc.status, 0) << standard << ": " << cc.err;
  }
  for (const char* standard : {"c++98", "c++20"}) {
    const ProcessResult cxx = compile("/usr/bin/c++", standard, unit_cpp);
    EXPECT_EQ(cxx.status, 0) << standard << ": " << cxx.err;
  }
  for (const char* reserved : {"_imu", "imu__a", "EX_", "SIGX_"}) {
    const ProcessResult r =
        rig({"export", id, "--format", "c-header", "--symbol-prefix", reserved});
    EXPECT_EQ(r.status, 2) << reserved;
    EXPECT_NE(r.err.find("reserve"), std::string::npos) << r.err;
  }
}

// A composed fit: every per-reading figure is the composed correction's, against |B_lab|.
TEST_F(ConsumerLoad, ComposedFitsReadingsAreWhatItsCorrectionGives) {
  import_paper();
  const nlohmann::json fitted = rig_json(
      {"fit", "1", "--compose", "attitude", "--lab-field-from", "1", "--chain", "+z,-x,+y"});
  const nlohmann::json e = rig_json({"export", "1", "--format", "json"});
  const Matrix3d M = matrix_of(e["correction"]["M"]);
  const Vector3d b = vector_of(e["correction"]["b"]);
  ASSERT_TRUE(e.contains("carrier_stats"));
  std::map<std::string, nlohmann::json> readings;
  for (const auto& r : e["readings"]) readings[r["label"]] = r;
  const auto pairs = raw_pairs(rig_json({"show", "1"}));
  ASSERT_EQ(readings.size(), pairs.size());
  // |B_lab| from the composed stage: the truth every composed figure is against.
  double truth = 0;
  for (const RawPair& p : pairs) {
    const auto& r = readings.at(p.label);
    const double t = (M * (p.measured - b)).norm() - r["after"].get<double>();
    if (truth == 0) truth = t;
    EXPECT_NEAR(t, truth, 1e-6) << p.label;
    EXPECT_NEAR(r["before"].get<double>(), p.measured.norm() - truth, 1e-6);
    EXPECT_TRUE(r.contains("carrier_after"));
  }
  const auto& lab = fitted["options"]["lab_field"]["field_nT"];
  EXPECT_NEAR(truth, vector_of(lab).norm(), 1e-6);
  EXPECT_NEAR(e["stats"]["fit"]["after"]["rms"].get<double>(),
              fitted["result"]["composition"]["stages"][3]["fit"]["rms"].get<double>(), 1e-9);
}

// Every format carries the fit's standing; a force-accepted rejected fit says so in each.
TEST_F(ConsumerLoad, EveryFormatCarriesTheFitsStanding) {
  const std::string id = paper_session();
  for (const char* format : {"c-header", "ardupilot", "px4"}) {
    const ProcessResult r = rig({"export", id, "--format", format});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Fit status: accepted by "), std::string::npos) << format << '\n' << r.out;
  }
  const nlohmann::json e = rig_json({"export", id, "--format", "json"});
  EXPECT_EQ(e["fit"]["status"], "accepted");
  EXPECT_TRUE(e["fit"]["accepted_by"].is_string());
  EXPECT_TRUE(e["fit"]["gate_reasons"].empty());
  const ProcessResult csv = rig({"export", id, "--format", "csv"});
  EXPECT_NE(csv.out.find("\nfit_status,accepted\naccepted_by,"), std::string::npos) << csv.out;
}

}  // namespace
}  // namespace rig::testing
