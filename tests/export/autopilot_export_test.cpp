// The ArduPilot and PX4 files applied with each autopilot's own correction, written here from
// its source, to the session's raw readings as the store gives them back: the corrected total
// fields are rig's (docs/export-format.md).
#include <gtest/gtest.h>

#include "export_test_util.h"

namespace rig::testing {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

class AutopilotExport : public RigCommand {
 protected:
  // Imports `csv` as a session, fits and accepts it; returns the session id as text.
  std::string session_of(const std::string& csv, const std::string& name) {
    const auto file = dir_ / (name + ".csv");
    write_text(file, csv);
    const ProcessResult imported = rig({"import", file.string(), "--sensor", name});
    EXPECT_EQ(imported.status, 0) << imported.err;
    const std::string id = std::to_string(++sessions_);
    const ProcessResult fitted = rig({"fit", id});
    EXPECT_EQ(fitted.status, 0) << fitted.err;
    const ProcessResult accepted = rig({"accept", id, "--fit", std::to_string(sessions_)});
    EXPECT_EQ(accepted.status, 0) << accepted.err;
    return id;
  }
  // A carrier with a few degrees of mounting rotation, hard and soft iron.
  std::string rotated_session(double angle_deg = 4.0) {
    const Matrix3d soft =
        (Matrix3d() << 1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01).finished();
    return session_of(
        synthetic_csv(rotation_deg(angle_deg, Vector3d(1, 2, 3)) * soft, Vector3d(1200, -800, 450)),
        "rotated");
  }

  int sessions_ = 0;
};

// ArduPilot (AP_Compass_Backend::correct_field): mag = mat (raw + offsets), raw in mG,
// mat = [[DIA_X, ODI_X, ODI_Y], [ODI_X, DIA_Y, ODI_Z], [ODI_Y, ODI_Z, DIA_Z]].
Vector3d ardupilot_correct(const std::map<std::string, double>& p, const std::string& n,
                           const Vector3d& raw_mG) {
  const auto v = [&](const std::string& name) { return p.at("COMPASS_" + name); };
  Matrix3d mat;
  mat << v("DIA" + n + "_X"), v("ODI" + n + "_X"), v("ODI" + n + "_Y"),  //
      v("ODI" + n + "_X"), v("DIA" + n + "_Y"), v("ODI" + n + "_Z"),     //
      v("ODI" + n + "_Y"), v("ODI" + n + "_Z"), v("DIA" + n + "_Z");
  const Vector3d offsets(v("OFS" + n + "_X"), v("OFS" + n + "_Y"), v("OFS" + n + "_Z"));
  return mat * (raw_mG + offsets);
}

// PX4 (sensor_calibration Magnetometer::Correct, without power compensation):
// scale (raw - offset), raw in gauss, scale symmetric with ODIAG = (xy, xz, yz).
Vector3d px4_correct(const std::map<std::string, double>& p, const std::string& prefix,
                     const Vector3d& raw_G) {
  const auto v = [&](const std::string& name) { return p.at(prefix + name); };
  Matrix3d scale;
  scale << v("XSCALE"), v("XODIAG"), v("YODIAG"),  //
      v("XODIAG"), v("YSCALE"), v("ZODIAG"),       //
      v("YODIAG"), v("ZODIAG"), v("ZSCALE");
  const Vector3d offset(v("XOFF"), v("YOFF"), v("ZOFF"));
  return scale * (raw_G - offset);
}

TEST_F(AutopilotExport, ArdupilotFileGivesRigsTotalFieldErrorsWithArdupilotsFormula) {
  for (const std::string& id : {std::string("1"), std::string("2")}) {
    if (id == "1")
      session_of(read_text(kData + "/paper-table1.csv"), "FVM-400");
    else
      rotated_session();
    const ProcessResult r = rig({"export", id, "--format", "ardupilot"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto params = read_ardupilot_params(r.out);
    EXPECT_EQ(params.size(), 11u);  // with COMPASS_ORIENT, the frame the values are for
    EXPECT_EQ(params.at("COMPASS_SCALE"), 0.0);
    const auto after = after_errors(rig_json({"export", id, "--format", "json"}));
    const auto pairs = raw_pairs(rig_json({"show", id}));
    ASSERT_FALSE(pairs.empty());
    for (const RawPair& p : pairs) {
      const Vector3d corrected_nT = 100.0 * ardupilot_correct(params, "", p.measured / 100.0);
      EXPECT_NEAR(corrected_nT.norm() - p.reference.norm(), after.at(p.label), 0.05)
          << "session " << id << " reading " << p.label;
    }
  }
}

TEST_F(AutopilotExport, Px4FileGivesRigsTotalFieldErrorsWithPx4sFormula) {
  for (const std::string& id : {std::string("1"), std::string("2")}) {
    if (id == "1")
      session_of(read_text(kData + "/paper-table1.csv"), "FVM-400");
    else
      rotated_session();
    const ProcessResult r = rig({"export", id, "--format", "px4"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("# Onboard parameters for Vehicle 1\n", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("\n# Vehicle-Id Component-Id Name Value Type\n"), std::string::npos);
    const auto params = read_qgc_params(r.out);
    EXPECT_EQ(params.size(), 9u);
    const auto after = after_errors(rig_json({"export", id, "--format", "json"}));
    for (const RawPair& p : raw_pairs(rig_json({"show", id}))) {
      const Vector3d corrected_nT = 1e5 * px4_correct(params, "CAL_MAG0_", p.measured / 1e5);
      EXPECT_NEAR(corrected_nT.norm() - p.reference.norm(), after.at(p.label), 0.05)
          << "session " << id << " reading " << p.label;
    }
  }
}

TEST_F(AutopilotExport, InstancesNameTheParametersOfThatCompass) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const ProcessResult ap2 = rig({"export", "1", "--format", "ardupilot", "--instance", "2"});
  ASSERT_EQ(ap2.status, 0) << ap2.err;
  const auto p2 = read_ardupilot_params(ap2.out);
  for (const char* name : {"COMPASS_OFS2_X", "COMPASS_DIA2_Z", "COMPASS_ODI2_Y", "COMPASS_SCALE2"})
    EXPECT_TRUE(p2.count(name)) << name;
  const auto p1 = read_ardupilot_params(rig({"export", "1", "--format", "ardupilot"}).out);
  EXPECT_EQ(p1.at("COMPASS_OFS_X"), p2.at("COMPASS_OFS2_X"));
  const ProcessResult px3 = rig({"export", "1", "--format", "px4", "--instance", "3"});
  ASSERT_EQ(px3.status, 0) << px3.err;
  EXPECT_TRUE(read_qgc_params(px3.out).count("CAL_MAG3_ZODIAG"));
  for (const char* bad : {"0", "4"})
    EXPECT_EQ(rig({"export", "1", "--format", "ardupilot", "--instance", bad}).status, 2) << bad;
  for (const char* bad : {"-1", "4"})
    EXPECT_EQ(rig({"export", "1", "--format", "px4", "--instance", bad}).status, 2) << bad;
}

TEST_F(AutopilotExport, OptionsThatDoNotApplyToTheFormatExitTwo) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const std::vector<std::vector<std::string>> refused = {
      {"--format", "json", "--instance", "2"},
      {"--format", "c-header", "--instance", "1"},
      {"--format", "ardupilot", "--units", "mG"},
      {"--format", "px4", "--units", "G"},
      {"--format", "json", "--units", "uT"},
      {"--format", "csv", "--symbol-prefix", "mag_"},
      {"--format", "px4", "--type", "float"},
      {"--format", "c-header", "--lsb-per-unit", "1090"},
      {"--format", "c-header", "--units", "LSB"},
      {"--format", "c-header", "--units", "LSB", "--lsb-per-unit", "-3"},
      {"--format", "c-header", "--symbol-prefix", "9lives_"},
      {"--format", "c-header", "--symbol-prefix", "a-b"}};
  for (auto args : refused) {
    args.insert(args.begin(), {"export", "1"});
    const ProcessResult r = rig(args);
    EXPECT_EQ(r.status, 2) << args[3] << " " << args[4] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

TEST_F(AutopilotExport, RotationBeyondADegreeIsWarnedAndWrittenInTheFile) {
  const std::string id = rotated_session(4.0);
  for (const char* format : {"ardupilot", "px4"}) {
    const ProcessResult r = rig({"export", id, "--format", format});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("warning: the correction of fit"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("# WARNING: the correction of fit"), std::string::npos) << r.out;
    // The rotation's angle, about 4 degrees, is in the file's comment.
    EXPECT_NE(r.out.find("R, the mounting rotation: 4.0"), std::string::npos) << r.out;
  }
  EXPECT_NE(rig({"export", id, "--format", "ardupilot"}).out.find("COMPASS_ORIENT"),
            std::string::npos);
  EXPECT_NE(rig({"export", id, "--format", "px4"}).out.find("CAL_MAG0_ROT"), std::string::npos);
}

TEST_F(AutopilotExport, ValuesTheAutopilotWouldRejectAreRefusedWithTheLimit) {
  // Hard iron of 3 000 mG: beyond COMPASS_OFFS_MAX (1800 mG); PX4 takes any offset.
  const std::string big_offset =
      session_of(synthetic_csv(Matrix3d::Identity(), Vector3d(300000, 0, 0)), "iron");
  ProcessResult r = rig({"export", big_offset, "--format", "ardupilot"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("COMPASS_OFFS_MAX"), std::string::npos) << r.err;
  EXPECT_EQ(rig({"export", big_offset, "--format", "px4"}).status, 0);
  // A sensor reading a quarter of the field: M = 4 is beyond PX4's 3.0, within ArduPilot's 5.
  const std::string weak =
      session_of(synthetic_csv(0.25 * Matrix3d::Identity(), Vector3d::Zero()), "weak");
  r = rig({"export", weak, "--format", "px4"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("CAL_MAG0_XSCALE"), std::string::npos) << r.err;
  EXPECT_EQ(rig({"export", weak, "--format", "ardupilot"}).status, 0);
  // One fifth: M = 5.5 is beyond both.
  const std::string weaker = session_of(
      synthetic_csv(Matrix3d(Vector3d(1, 1, 0.18).asDiagonal()), Vector3d::Zero()), "weaker");
  r = rig({"export", weaker, "--format", "ardupilot"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("COMPASS_DIA_Z"), std::string::npos) << r.err;
}

TEST_F(AutopilotExport, AMirroredAxisIsRefusedForAutopilots) {
  const Matrix3d mirror = Vector3d(1, -1, 1).asDiagonal();
  const std::string id = session_of(synthetic_csv(mirror, Vector3d(100, 0, 0)), "mirrored");
  for (const char* format : {"ardupilot", "px4"}) {
    const ProcessResult r = rig({"export", id, "--format", format});
    EXPECT_EQ(r.status, 2) << format;
    EXPECT_NE(r.err.find("reflection"), std::string::npos) << r.err;
  }
  EXPECT_EQ(rig({"export", id, "--format", "c-header"}).status, 0);  // firmware applies any M
}

}  // namespace
}  // namespace rig::testing
