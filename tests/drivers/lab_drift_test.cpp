// The simulator's drifting lab field (issue 28, item 1): reproducible from its seed, and seen
// alike by the table's sensor and by the reference magnetometer, bar their noise.
#include "rig/drivers/lab_drift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rig/drivers/errors.h"
#include "rig/drivers/kinematics.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"

namespace rig::drivers {
namespace {

// The default profile with tests/data/reference-magnetometer.toml appended: a reference
// magnetometer on input registers 200.. of the same server.
std::string reference_section() {
  std::ifstream in(std::string(RIG_TEST_DATA_DIR) + "/reference-magnetometer.toml");
  std::stringstream text;
  text << in.rdbuf();
  return "\n" + text.str();
}

RigProfile reference_profile() {
  return parse_profile(load_default_profile().text + reference_section(), "reference.toml");
}

LabDriftOptions walk_and_step() {
  LabDriftOptions o;
  o.walk_nt_per_sqrt_min = 3.0;
  o.diurnal_nt = 10.0;
  o.disturbances.push_back(parse_disturbance("30:60:20,-5,0"));
  return o;
}

TEST(LabDrift, DisturbanceSpecsParseAndBadOnesAreRefused) {
  const Disturbance d = parse_disturbance("300:60:20,0,-1.5");
  EXPECT_EQ(d.t0_s, 300.0);
  EXPECT_EQ(d.duration_s, 60.0);
  EXPECT_EQ(d.step_nt, Eigen::Vector3d(20.0, 0.0, -1.5));
  for (const char* bad : {"", "300", "300:60", "300:60:1,2", "300:0:1,2,3", "-1:5:1,2,3",
                          "300:60:1,2,3,4", "a:60:1,2,3", "300:60:1,,3"}) {
    EXPECT_THROW(parse_disturbance(bad), ProfileError) << bad;
  }
}

TEST(LabDrift, TheSameSeedGivesTheSameSeriesHoweverItIsRead) {
  LabDrift dense(walk_and_step(), 7);
  LabDrift sparse(walk_and_step(), 7);
  LabDrift other(walk_and_step(), 8);
  std::vector<Eigen::Vector3d> seen;
  for (int i = 0; i < 4000; ++i) seen.push_back(dense.at(0.05 * i));
  // Read backwards and at other times: the series is the seed's, not the reader's.
  for (int i = static_cast<int>(seen.size()) - 1; i >= 0; i -= 37) {
    EXPECT_EQ(sparse.at(0.05 * i), seen[static_cast<std::size_t>(i)]) << i;
  }
  EXPECT_GT((other.at(150.0) - sparse.at(150.0)).norm(), 0.1);
  EXPECT_EQ(dense.at(0.0), Eigen::Vector3d::Zero());
  // The disturbance is there from 30 s for 60 s, and gone after.
  EXPECT_NEAR((dense.at(31.0) - dense.at(29.0))(0), 20.0, 3.0);
  EXPECT_NEAR((dense.at(91.0) - dense.at(89.0))(0), -20.0, 3.0);
}

TEST(LabDrift, TheWalkSpreadsAsItsRatePerSquareRootMinute) {
  LabDriftOptions o;
  o.walk_nt_per_sqrt_min = 3.0;
  double sum_sq = 0.0;
  constexpr int kSeeds = 400;
  for (int seed = 0; seed < kSeeds; ++seed) {
    LabDrift walk(o, static_cast<std::uint64_t>(seed));
    sum_sq += walk.at(240.0).squaredNorm();
  }
  // Four minutes: sigma 3 * sqrt(4) = 6 nT per axis, over 3 * 400 draws (about 4 % spread).
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * kSeeds)), 6.0, 0.6);
}

class DriftingSimulator : public ::testing::Test {
 protected:
  void start(double gradient, double walk_nt_per_sqrt_min) {
    SimOptions options;
    options.profile = reference_profile();
    options.truth = default_truth();
    // An ideal sensor, so that its reading is the rotated lab field itself.
    options.truth.offset_nt.setZero();
    options.truth.scale.setOnes();
    options.truth.non_orthogonality.setIdentity();
    options.port = 0;
    options.speed = 5.0;
    options.seed = 11;
    options.drift.walk_nt_per_sqrt_min = walk_nt_per_sqrt_min;
    options.drift.disturbances.push_back(parse_disturbance("0:3600:150,-80,40"));
    options.reference.gradient = gradient;
    sim_ = std::make_unique<Simulator>(options);
    sim_->start();
    client_ = options.profile;
    apply_endpoint(client_, "127.0.0.1:" + std::to_string(sim_->port()));
    truth_ = options.truth;
  }
  std::unique_ptr<Simulator> sim_;
  RigProfile client_;
  MagneticTruth truth_;
};

TEST_F(DriftingSimulator, TheTablesSensorAndTheReferenceSeeOneDrift) {
  start(1.0, 20.0);
  ModbusMagnetometer sensor(client_);
  auto reference = make_reference_magnetometer(client_);
  ASSERT_NE(reference, nullptr);
  sensor.connect();
  reference->connect();
  const Eigen::Vector3d b = truth_.lab_field_nt;
  const Eigen::Matrix3d r = attitude_rotation(client_.kinematics, sim_->true_attitude());
  double sum_sq = 0.0;
  double largest_drift = 0.0;
  constexpr int kPairs = 40;
  for (int i = 0; i < kPairs; ++i) {
    const MagnetometerReading s = sensor.read();
    const MagnetometerReading ref = reference->read();
    const Eigen::Vector3d table_seen =
        r * Eigen::Vector3d(s.field_nt[0], s.field_nt[1], s.field_nt[2]) - b;
    const Eigen::Vector3d reference_seen =
        Eigen::Vector3d(ref.field_nt[0], ref.field_nt[1], ref.field_nt[2]) - b;
    sum_sq += (table_seen - reference_seen).squaredNorm();
    largest_drift = std::max(largest_drift, reference_seen.norm());
  }
  // The sensor's 1.5 nT and the reference's 0.2 nT per axis, plus the walk between the two
  // reads (even 50 real ms apart on a loaded machine: 0.25 simulated s, about 1.3 nT).
  EXPECT_LT(std::sqrt(sum_sq / (3.0 * kPairs)), 4.0);
  EXPECT_GT(largest_drift, 100.0);  // the disturbance and the walk are there
}

TEST_F(DriftingSimulator, TheReferenceSeesTheDriftTimesItsGradient) {
  start(2.0, 0.0);  // the step alone: the same at any time
  auto reference = make_reference_magnetometer(client_);
  reference->connect();
  const MagnetometerReading ref = reference->read();
  const double t = sim_->sim_time();
  const Eigen::Vector3d seen =
      Eigen::Vector3d(ref.field_nt[0], ref.field_nt[1], ref.field_nt[2]) - truth_.lab_field_nt;
  EXPECT_LT((seen - 2.0 * sim_->drift_at(t)).cwiseAbs().maxCoeff(), 5.0)
      << seen.transpose() << " vs 2 x " << sim_->drift_at(t).transpose();
}

TEST(ReferenceProfile, IsParsedWithItsOwnKeysAndRegistersMustNotOverlap) {
  const RigProfile p = reference_profile();
  ASSERT_TRUE(p.reference);
  EXPECT_EQ(p.reference->period, std::chrono::milliseconds(20));
  EXPECT_EQ(p.reference->max_gap_s, 1.0);
  EXPECT_TRUE(std::holds_alternative<ModbusMagnetometerProfile>(p.reference->sensor.kind));
  EXPECT_FALSE(load_default_profile().reference);
  std::string clash = load_default_profile().text + reference_section();
  clash.replace(clash.find("address = 202"), 13, "address = 102");
  EXPECT_THROW(parse_profile(clash, "clash.toml"), ProfileError);
  std::string typo = load_default_profile().text + reference_section();
  typo.replace(typo.find("max_gap_s"), 9, "max_gap_z");
  EXPECT_THROW(parse_profile(typo, "typo.toml"), ProfileError);
}

}  // namespace
}  // namespace rig::drivers
