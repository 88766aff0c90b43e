// Issue 31: the truth's temperature model, the simulated chamber, the profile's [chamber] and
// the Modbus chamber driver against the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "../../drivers/src/sim/thermal_chamber.h"
#include "rig/drivers/chamber.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/kinematics.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

MagneticTruth tempco_truth() {
  MagneticTruth t = default_truth();
  t.reference_temperature_c = 20.0;
  t.offset_tempco_nt_c = {2.0, -1.0, 0.5};
  t.offset_tempco2_nt_c2 = {0.01, 0.0, -0.02};
  t.scale_tempco_per_c = {30e-6, -10e-6, 5e-6};
  return t;
}

TEST(ThermalTruth, OffsetAndScaleArePolynomialsInTheTemperatureFromT0) {
  const MagneticTruth t = tempco_truth();
  EXPECT_TRUE(t.offset_at(20.0).isApprox(t.offset_nt, 1e-15));
  EXPECT_TRUE(t.scale_at(20.0).isApprox(t.scale, 1e-15));
  // dT = 40: o = o0 + 40 o1 + 1600 o2, S = S0 (1 + 40 s1).
  EXPECT_NEAR(t.offset_at(60.0)(0), 35.0 + 80.0 + 16.0, 1e-12);
  EXPECT_NEAR(t.offset_at(60.0)(2), 15.0 + 20.0 - 32.0, 1e-12);
  EXPECT_NEAR(t.scale_at(60.0)(0), 1.002 * (1.0 + 40.0 * 30e-6), 1e-15);
  // The field at T is S(T) (C F) + o(T) without the carrier.
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d cf = t.non_orthogonality * t.lab_field_nt;
  const Eigen::Vector3d want = t.scale_at(-20.0).cwiseProduct(cf) + t.offset_at(-20.0);
  EXPECT_TRUE(t.expected_field(r, false, -20.0).isApprox(want, 1e-14));
  // Without an argument: the truth's fixed temperature, as before issue 31.
  EXPECT_TRUE(t.expected_field(r, false).isApprox(t.expected_field(r, false, t.temperature_c)));
}

TEST(ThermalTruth, TruthFileGivesTheCoefficientsAndTheChamber) {
  const MagneticTruth t = parse_truth(
      "[sensor]\nreference_temperature = 25\noffset_tempco = [2, 2, 2]\n"
      "offset_tempco2 = [0.1, 0, 0]\nscale_tempco_ppm = [30, 30, 30]\n"
      "[chamber]\nlag_s = 60\nsensor_lag_s = 90\nhunt = 1.5\nhunt_period_s = 300\n",
      "truth.toml");
  EXPECT_EQ(t.reference_temperature_c, 25.0);
  EXPECT_EQ(t.offset_tempco_nt_c, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(t.offset_tempco2_nt_c2(0), 0.1);
  EXPECT_NEAR(t.scale_tempco_per_c(1), 30e-6, 1e-18);
  EXPECT_EQ(t.chamber_lag_s, 60.0);
  EXPECT_EQ(t.sensor_lag_s, 90.0);
  EXPECT_EQ(t.chamber_hunt_c, 1.5);
  EXPECT_EQ(t.chamber_hunt_period_s, 300.0);
  EXPECT_THROW(parse_truth("[chamber]\nlag_s = 0\n", "truth.toml"), ProfileError);
  EXPECT_THROW(parse_truth("[chamber]\nlag = 3\n", "truth.toml"), ProfileError);
}

TEST(SimChamber, AirRampsAtTheLimitLagsAndTheSensorLagsTheAir) {
  ChamberProfile profile;
  profile.ramp_c_per_min = 2.0;
  MagneticTruth truth;
  truth.temperature_c = 20.0;
  truth.chamber_lag_s = 120.0;
  truth.sensor_lag_s = 300.0;
  sim::ThermalChamber c(profile, truth);
  c.set_setpoint(60.0, 0.0);
  // After 10 min the ramped setpoint is at 40 C; the air, 120 s behind a 2 C/min ramp, trails
  // it by ramp x lag (1 - e^(-t/lag)) = 4 (1 - e^-5) C; the sensor trails the air by up to
  // another 2 C/min x 300 s = 10 C, less its own transient (e^-2 of it left).
  const double air = c.air(600.0);
  EXPECT_NEAR(air, 40.0 - 4.0 * (1.0 - std::exp(-5.0)), 0.01);
  const double sensor = c.sensor(600.0);
  EXPECT_LT(sensor, air - 5.0);
  EXPECT_GT(sensor, 20.0);
  // Long after: both at the setpoint.
  EXPECT_NEAR(c.air(20000.0), 60.0, 1e-6);
  EXPECT_NEAR(c.sensor(20000.0), 60.0, 1e-6);
}

TEST(SimChamber, AHuntingChamberNeverSettlesInItsAir) {
  ChamberProfile profile;
  MagneticTruth truth;
  truth.temperature_c = 20.0;
  truth.chamber_hunt_c = 1.0;
  truth.chamber_hunt_period_s = 400.0;
  sim::ThermalChamber c(profile, truth);
  EXPECT_NEAR(c.air(20000.0 + 100.0), 21.0, 1e-9);  // a quarter period: the crest
  EXPECT_NEAR(c.air(20000.0 + 300.0), 19.0, 1e-9);
}

TEST(ChamberProfile, TheDefaultProfileHasOneAndBadEntriesNameTheirLine) {
  const RigProfile p = load_default_profile();
  ASSERT_TRUE(p.chamber);
  EXPECT_EQ(p.chamber->setpoint.table, Table::kHolding);
  EXPECT_EQ(p.chamber->ramp_c_per_min, 2.0);
  EXPECT_EQ(p.chamber->soak.within_c, 0.2);
  EXPECT_EQ(p.chamber->soak.hold, std::chrono::seconds(300));
  const std::string text = p.text;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  try {
    parse_profile(replaced("setpoint = { table = \"holding\"", "setpoint = { table = \"input\""),
                  "lab.toml");
    ADD_FAILURE() << "an input setpoint parsed";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("chamber.registers.setpoint"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_profile(replaced("ramp_C_per_min = 2.0", "ramp_C_per_min = 0"), "lab.toml"),
               ProfileError);
  EXPECT_THROW(parse_profile(replaced("for_min = 5", "for_min = -1"), "lab.toml"), ProfileError);
  EXPECT_THROW(parse_profile(replaced("max_C = 85.0", "max_C = -50.0"), "lab.toml"), ProfileError);
  // Overlapping a magnetometer register is refused as any overlap.
  EXPECT_THROW(parse_profile(replaced("address = 110, type = \"int16\", scale = 0.01 }",
                                      "address = 108, type = \"int16\", scale = 0.01 }"),
                             "lab.toml"),
               ProfileError);
}

class ChamberOverModbus : public testing::SimTest {
 protected:
  void SetUp() override {
    MagneticTruth truth = tempco_truth();
    truth.offset_tempco_nt_c = {50.0, 50.0, 50.0};  // well above the noise
    truth.temperature_c = 20.0;
    // A quick chamber, so that the tests take seconds.
    truth.chamber_lag_s = 20.0;
    truth.sensor_lag_s = 30.0;
    RigProfile profile = load_default_profile();
    profile.chamber->ramp_c_per_min = 30.0;
    start(profile, {}, std::chrono::milliseconds(0), truth);
    truth_ = truth;
  }
  MagneticTruth truth_;
};

TEST_F(ChamberOverModbus, TheSetpointDrivesTheAirAndTheSensorAtTheSimulatorsSpeed) {
  ModbusChamber chamber(client_);
  chamber.connect();
  EXPECT_NEAR(chamber.read().measured_c, 20.0, 0.01);
  chamber.set_setpoint(-20.0);
  EXPECT_NEAR(chamber.read().setpoint_c, -20.0, 0.005);
  // Simulated time runs kSpeed times real time, for the chamber as for the table: after 50
  // simulated seconds (2 real) the 30 C/min ramp, 20 s behind, has moved the air by more than
  // 10 C; at real speed it would be at most 1 C in 2 s.
  while (sim_->sim_time() < 50.0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ChamberReading r = chamber.read();
  EXPECT_LT(r.measured_c, 10.0);
  // The sensor lags the air.
  EXPECT_GT(sim_->sensor_temperature(), r.measured_c);
  // Outside the profile's limits: refused before anything is written.
  EXPECT_THROW(chamber.set_setpoint(120.0), LimitError);
  EXPECT_NEAR(chamber.read().setpoint_c, -20.0, 0.005);
}

TEST_F(ChamberOverModbus, TheSensorReadsItsFieldAtItsOwnTemperature) {
  ModbusChamber chamber(client_);
  chamber.connect();
  chamber.set_setpoint(-40.0);
  while (sim_->sensor_temperature() > 10.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto magnetometer = make_magnetometer(client_);
  magnetometer->connect();
  const MagnetometerReading r = magnetometer->read();
  ASSERT_TRUE(r.temperature_c);
  EXPECT_LT(*r.temperature_c, 11.0);
  const Eigen::Matrix3d rotation = attitude_rotation(client_.kinematics, sim_->true_attitude());
  const Eigen::Vector3d at_t = truth_.expected_field(rotation, false, *r.temperature_c);
  const Eigen::Vector3d at_20 = truth_.expected_field(rotation, false, 20.0);
  for (Eigen::Index k = 0; k < 3; ++k) {
    // 1.5 nT noise, 0.02 C of temperature noise at 50 nT/C, the register's 0.01 nT and C.
    EXPECT_NEAR(r.field_nt[static_cast<std::size_t>(k)], at_t(k), 10.0);
    EXPECT_GT(std::abs(r.field_nt[static_cast<std::size_t>(k)] - at_20(k)), 100.0);
  }
}

}  // namespace
}  // namespace rig::drivers
