// The Modbus drivers against the simulator over real loopback TCP: home, move, wait for
// in-position, read the magnetometer, and every injected fault.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::SimTest;

class Drivers : public SimTest {
 protected:
  void SetUp() override {
    SimTest::SetUp();
    turntable_ = std::make_unique<ModbusTurntable>(client_);
    turntable_->connect();
  }
  void ready() {
    turntable_->enable();
    turntable_->home();
    wait_homed(*turntable_, seconds(5));
  }
  // The mean of n readings minus the truth at the table's true attitude.
  Eigen::Vector3d mean_error(Magnetometer& m, int n, bool carrier) {
    const Eigen::Vector3d truth = sim_->expected_field(sim_->true_attitude(), carrier);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const double sigma = default_truth().noise_nt;
    for (int i = 0; i < n; ++i) {
      const MagnetometerReading r = m.read();
      const Eigen::Vector3d f(r.field_nt[0], r.field_nt[1], r.field_nt[2]);
      EXPECT_LT((f - truth).cwiseAbs().maxCoeff(), 6.0 * sigma + 0.02) << f.transpose();
      sum += f;
    }
    return sum / n - truth;
  }
  std::unique_ptr<ModbusTurntable> turntable_;
};

TEST_F(Drivers, HomesMovesWaitsInPositionAndReadsTheTruth) {
  ready();
  const Attitude target{45.0, 12.0, 16.0};
  turntable_->move_to(target);
  const TurntableStatus s = wait_in_position(*turntable_, target, seconds(5));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.axes[i].position_deg, target[i], turntable_->limits()[i].in_position_deg);
    EXPECT_TRUE(s.axes[i].homed);
  }
  EXPECT_NEAR(sim_->true_attitude().gamma_deg, 12.0, 1e-9);

  ModbusMagnetometer magnetometer(client_);
  magnetometer.connect();
  const int n = 25;
  const double tolerance = 5.0 * default_truth().noise_nt / std::sqrt(n) + 0.02;
  EXPECT_LT(mean_error(magnetometer, n, false).cwiseAbs().maxCoeff(), tolerance);

  ModbusFixture fixture(client_);
  fixture.set("carrier", true);
  EXPECT_TRUE(fixture.get("carrier"));
  EXPECT_TRUE(sim_->carrier_present());
  // The first reading may predate the carrier's arrival: skip it.
  magnetometer.read();
  EXPECT_LT(mean_error(magnetometer, n, true).cwiseAbs().maxCoeff(), tolerance);
  fixture.set("carrier", false);
  EXPECT_FALSE(sim_->carrier_present());
  EXPECT_THROW(fixture.set("slide", true), LimitError);
}

// Issue 26, finding 4: after a run has wound the heading up to 1368 degrees, homing goes the
// short way, to the nearest whole turn (72 degrees, about 5 s), not back through 1368 (91 s),
// and the heading counts from 0 again.
TEST_F(Drivers, AContinuousAxisHomesTheShortWayAndCountsFromZeroAgain) {
  ready();
  const Attitude wound{1368.0, 0.0, 0.0};
  turntable_->move_to(wound);
  wait_in_position(*turntable_, wound, seconds(10));
  const auto start = std::chrono::steady_clock::now();
  turntable_->home();
  const TurntableStatus s = wait_homed(*turntable_, seconds(10));
  const double simulated_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() *
      testing::kSpeed;
  EXPECT_LT(simulated_s, 20.0);  // 72 degrees at the homing rate (15 deg/s) and back
  EXPECT_NEAR(s.axes[0].position_deg, 0.0, 0.05);
  EXPECT_NEAR(sim_->true_attitude().phi_deg, 0.0, 1e-9);
}

TEST_F(Drivers, MagnetometerNeverReadsASampleTwice) {
  ModbusMagnetometer magnetometer(client_);
  std::set<std::uint64_t> seen;
  std::uint64_t last = 0;
  for (int i = 0; i < 30; ++i) {
    const MagnetometerReading r = magnetometer.read();
    ASSERT_TRUE(r.sample);
    EXPECT_TRUE(seen.insert(*r.sample).second) << "sample " << *r.sample << " read twice";
    if (i > 0) {
      EXPECT_GT(*r.sample, last);
    }
    last = *r.sample;
    ASSERT_TRUE(r.temperature_c);
    EXPECT_NEAR(*r.temperature_c, 23.0, 0.2);
  }
}

TEST_F(Drivers, RefusesForbiddenMovesBeforeWritingAnything) {
  ready();
  const auto before = sim_->requests_served();
  EXPECT_THROW(turntable_->move_to({0.0, 95.0, 0.0}), LimitError);
  EXPECT_THROW(turntable_->move_to({0.0, 0.0, -90.5}), LimitError);
  EXPECT_THROW(turntable_->move_to({0.0, 0.0, 0.0}, {std::nullopt, 25.0, std::nullopt}),
               LimitError);
  EXPECT_THROW(turntable_->move_to({NAN, 0.0, 0.0}), LimitError);
  EXPECT_EQ(sim_->requests_served(), before);
  // The continuous outer axis takes any heading.
  EXPECT_NO_THROW(turntable_->move_to({400.0, 0.0, 0.0}));
  turntable_->stop();
}

TEST_F(Drivers, MoveBeforeHomingIsAClearError) {
  turntable_->enable();
  try {
    turntable_->move_to({10.0, 0.0, 0.0});
    FAIL() << "moved without homing";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.device(), "turntable");
    EXPECT_EQ(e.function(), "move_to");
    EXPECT_NE(std::string(e.what()).find("not homed"), std::string::npos);
  }
}

TEST_F(Drivers, DroppedReplyIsRetriedOnAFreshConnection) {
  const auto before = sim_->requests_served();
  sim_->inject(parse_fault("drop"));
  const TurntableStatus s = turntable_->status();
  EXPECT_FALSE(s.fault);
  EXPECT_EQ(sim_->requests_served(), before + 2);  // the dropped one and the retry
}

TEST_F(Drivers, DelayedReplyWithinTheTimeoutIsJustSlow) {
  sim_->inject(parse_fault("delay=40ms"));
  const auto before = sim_->requests_served();
  EXPECT_NO_THROW(turntable_->status());
  EXPECT_EQ(sim_->requests_served(), before + 1);
}

TEST_F(Drivers, RepliesLaterThanTheTimeoutExhaustTheBoundedRetries) {
  sim_->inject(parse_fault("delay=200ms@0x3"));  // every attempt of the next status() read
  try {
    turntable_->status();
    FAIL() << "no error";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.device(), "turntable");
    EXPECT_EQ(e.function(), "read input registers");
    EXPECT_EQ(e.register_address(), 0);
    EXPECT_NE(std::string(e.what()).find("after 3 attempts"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(turntable_->status());  // and it recovers
}

TEST_F(Drivers, ExceptionResponseNamesDeviceFunctionAndRegister) {
  ready();
  sim_->inject(parse_fault("exception"));
  try {
    turntable_->move_to({10.0, 0.0, 0.0});  // the status read inside gets the exception
    FAIL() << "no error";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.device(), "turntable");
    EXPECT_EQ(e.function(), "read input registers");
    EXPECT_EQ(e.register_address(), 0);
    EXPECT_NE(std::string(e.what()).find("exception response"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(turntable_->status().any_moving());
}

TEST_F(Drivers, ClosedConnectionIsReopened) {
  sim_->inject(parse_fault("close"));
  EXPECT_NO_THROW(turntable_->status());
  EXPECT_NO_THROW(turntable_->status());
}

TEST_F(Drivers, FaultDuringAMoveStopsTheTurntableAndReportsIt) {
  ready();
  turntable_->move_to({180.0, 0.0, 0.0});
  sim_->inject(parse_fault("fault@2"));
  try {
    wait_in_position(*turntable_, {180.0, 0.0, 0.0}, seconds(5));
    FAIL() << "no fault";
  } catch (const DeviceFault& e) {
    EXPECT_EQ(e.kind(), DeviceFault::Kind::kFault);
    EXPECT_EQ(e.fault_code(), 9);
  }
  const TurntableStatus s = turntable_->status();
  EXPECT_TRUE(s.fault);
  EXPECT_FALSE(s.any_moving());
  EXPECT_LT(sim_->true_attitude().phi_deg, 180.0);
  EXPECT_THROW(turntable_->move_to({0.0, 0.0, 0.0}), DeviceFault);
  turntable_->reset_fault();
  EXPECT_FALSE(turntable_->status().fault);
}

TEST_F(Drivers, EmergencyStopIsADeviceFault) {
  ready();
  turntable_->move_to({90.0, 10.0, 0.0});
  sim_->inject(parse_fault("estop"));
  try {
    wait_in_position(*turntable_, {90.0, 10.0, 0.0}, seconds(5));
    FAIL() << "no e-stop";
  } catch (const DeviceFault& e) {
    EXPECT_EQ(e.kind(), DeviceFault::Kind::kEmergencyStop);
    EXPECT_NE(std::string(e.what()).find("emergency stop"), std::string::npos);
  }
  const TurntableStatus s = turntable_->status();
  EXPECT_TRUE(s.estop);
  EXPECT_FALSE(s.enabled);
  EXPECT_FALSE(s.any_moving());
}

TEST_F(Drivers, FaultAfterSimulatedSecondsFires) {
  sim_->inject(parse_fault("fault@0.5s"));
  const auto deadline = Clock::now() + seconds(2);
  bool fault = false;
  while (!fault && Clock::now() < deadline) fault = turntable_->status().fault;
  EXPECT_TRUE(fault);
}

TEST_F(Drivers, StopIsSafeWhenTheServerIsGone) {
  ready();
  turntable_->move_to({30.0, 0.0, 0.0});
  sim_.reset();                      // the server disappears
  EXPECT_FALSE(turntable_->stop());  // noexcept: it says it could not confirm the stop
  EXPECT_THROW(turntable_->status(), DeviceError);
}

TEST_F(Drivers, ConnectingToNothingFailsAfterTheRetries) {
  sim_.reset();
  ModbusTurntable nowhere(client_);
  try {
    nowhere.connect();
    FAIL() << "connected to nothing";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.function(), "connect");
  }
}

}  // namespace
}  // namespace rig::drivers
