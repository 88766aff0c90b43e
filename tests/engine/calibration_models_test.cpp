// The models beyond the paired fit, run on the simulator as a lab would run them: plane scans
// for the sensor's non-orthogonality, the single-phase attitude calibration against the lab
// field, and the paired calibration composed with the sensor's own (issue 5's must-shows).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "engine_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

Eigen::Vector3d vec(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Eigen::Matrix3d mat(const json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

class CalibrationModels : public EngineOnSimulator {
 protected:
  // `rig fit` as a user runs it on the fixture's database; the JSON report.
  json fit(int64_t session, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{RIG_BINARY, "--db", (dir_ / "rig.db").string(), "--json", "fit",
                                  std::to_string(session)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const ProcessResult r = run_process(argv);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? json::parse(r.out) : json();
  }

  // Runs a prepared procedure to the end; the simulated seconds it took.
  double run_to_end(const Prepared& p) {
    procedures::StopRequest stop;
    const double started = sim_->sim_time();
    const auto outcome = run(p.session, p.plan, stop);
    EXPECT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
    return sim_->sim_time() - started;
  }
};

TEST_F(CalibrationModels, PlaneScansRecoverTheSensorsNonOrthogonality) {
  const Eigen::Vector3d truth_deg(0.42, -0.27, 0.18);
  drivers::MagneticTruth truth = drivers::default_truth();
  truth.non_orthogonality = drivers::non_orthogonality_from_angles(truth_deg(0), truth_deg(1), truth_deg(2));
  start_simulator({}, truth);
  const Prepared p = prepare("plane-scan.toml");
  run_to_end(p);

  const json report = fit(p.session);  // the procedure's model: orthogonality
  const json& o = report["result"]["orthogonality"];
  ASSERT_TRUE(o.is_object()) << report.dump(2);
  const Eigen::Vector3d angles = vec(o["angles_deg"]);
  const Eigen::Vector3d sigma = vec(o["angle_std_error_deg"]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(angles(i), truth_deg(i), 0.05) << "angle " << i;
    // Within the stated uncertainty (3 sigma), and the uncertainty is not a vacuous one.
    EXPECT_LT(std::abs(angles(i) - truth_deg(i)), 3 * sigma(i) + 1e-4) << "angle " << i;
    EXPECT_LT(sigma(i), 0.02) << "angle " << i;
  }
  const Eigen::Matrix3d C = mat(o["C"]);
  EXPECT_LT((C - truth.non_orthogonality).cwiseAbs().maxCoeff(), 1e-3);
  // The return pass repeats the forward one: the simulator has no hysteresis, so what is left
  // is the noise of two averages (1.5 nT per sample).
  for (const auto& scan : o["scans"]) {
    EXPECT_EQ(scan["hysteresis"]["pairs"], 12);  // every return-pass point: 330 .. 0
    EXPECT_LT(scan["hysteresis"]["rms_all_nT"].get<double>(), 3.0);
  }
}

// Eq. 15 reads Fm = K (C F + Fc) + Fc with F the true field: the attitude model's A is K C, so
// C from the plane scans splits it into the sensor's C and the carrier's K and Fc.
TEST_F(CalibrationModels, OrthogonalityFromAPlaneScanSessionSeparatesSensorAndCarrier) {
  const Eigen::Vector3d truth_deg(0.42, -0.27, 0.18);
  drivers::MagneticTruth truth = drivers::default_truth();
  truth.non_orthogonality = drivers::non_orthogonality_from_angles(truth_deg(0), truth_deg(1), truth_deg(2));
  truth.scale.setOnes();  // eq. 15 exactly: A = K C, b = (K + I) Fc
  truth.offset_nt.setZero();
  start_simulator({}, truth);
  const Prepared scan = prepare("plane-scan.toml");
  run_to_end(scan);
  fit(scan.session);
  const Prepared single = prepare("attitude24.toml");
  run_to_end(single);

  const json report = fit(single.session, {"--orthogonality-from", std::to_string(scan.session)});
  const json& d = report["result"]["decomposition"];
  ASSERT_TRUE(d.is_object()) << report.dump(2);
  EXPECT_TRUE(d["orthogonality_given"].get<bool>());
  EXPECT_LT((mat(d["C"]) - truth.non_orthogonality).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((mat(d["K"]) - truth.soft_iron).cwiseAbs().maxCoeff(), 5e-4);
  EXPECT_LT((vec(d["Fc"]) - truth.hard_iron_nt).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_EQ(report["options"]["orthogonality_source"],
            "session " + std::to_string(scan.session) + " fit 1");
  // Without C the same A is taken for K alone, and is off by the sensor's angles.
  const json plain = fit(single.session, {"--model", "attitude"});
  EXPECT_GT((mat(plain["result"]["decomposition"]["K"]) - truth.soft_iron).cwiseAbs().maxCoeff(),
            3e-3);
}

TEST_F(CalibrationModels, SinglePhaseAttitudeAgreesWithThePairedCalibrationInHalfTheTime) {
  // Each run starts from the simulator's power-on attitude, as a run on a fresh rig would.
  const Prepared paired = prepare("sphere24.toml");
  const double paired_s = run_to_end(paired);
  start_simulator({});
  const Prepared single = prepare("attitude24.toml");
  const double single_s = run_to_end(single);

  // Paired: the carrier compensation, composed with the sensor's own calibration against the
  // profile's lab field, maps a raw reading on the carrier to the true field. Single phase:
  // the attitude model does the same from the carrier phase alone.
  const json composed = fit(paired.session, {"--compose", "attitude"});
  const json attitude = fit(single.session);
  ASSERT_TRUE(composed["result"]["composition"].is_object()) << composed.dump(2);
  ASSERT_EQ(attitude["result"]["model"], "attitude") << attitude.dump(2);
  const json& c = composed["result"]["composition"];
  const Eigen::Matrix3d M_paired = mat(c["M"]);
  const Eigen::Vector3d b_paired = vec(c["b"]);
  const Eigen::Matrix3d M_single = mat(attitude["result"]["M"]);
  const Eigen::Vector3d b_single = vec(attitude["result"]["b"]);
  // Within noise: both fits average 10 samples of 1.5 nT noise at 18 fit attitudes, so b is
  // known to well under 1 nT and M to a few 1e-5; the bounds leave room for both.
  EXPECT_LT((M_paired - M_single).cwiseAbs().maxCoeff(), 2e-4);
  EXPECT_LT((b_paired - b_single).cwiseAbs().maxCoeff(), 3.0);
  // Both correct the carrier's 2000-nT disturbance down to the noise, on held-out attitudes.
  EXPECT_LT(attitude["result"]["test_set"]["after"]["rms"].get<double>(), 3.0);
  for (const auto& stage : c["stages"]) {
    if (stage["name"] == "composed") {
      EXPECT_LT(stage["test"]["rms"].get<double>(), 3.0);
    }
    if (stage["name"] == "raw") {
      EXPECT_GT(stage["fit"]["max_abs"].get<double>(), 300.0);
    }
  }
  // The simulator's sensor is mounted square to the table.
  EXPECT_LT(attitude["result"]["attitude"]["frame"]["angle_deg"].get<double>(), 0.1);
  std::cout << "rig time: single " << single_s << " s, paired " << paired_s << " s\n";
  // One phase instead of two: about half the rig time.
  EXPECT_GT(single_s / paired_s, 0.4) << single_s << " s against " << paired_s << " s";
  EXPECT_LT(single_s / paired_s, 0.6) << single_s << " s against " << paired_s << " s";
}

}  // namespace
}  // namespace rig::testing
