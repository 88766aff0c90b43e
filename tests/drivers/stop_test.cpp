// Issue 10, the device side of "on any exit path the turntable is commanded to stop": a stop
// that is retried until the device confirms it, that gives up in bounded time when the link is
// gone, and waits that an operator's abort (on_poll) interrupts. Against the simulator over
// Modbus TCP on 127.0.0.1.
#include <gtest/gtest.h>

#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::SimTest;

// 3000 deg of the continuous heading at 30 deg/s: 100 simulated seconds, 4 real ones at
// kSpeed, far longer than any stop below takes.
constexpr Attitude kFarAway{3000.0, 0.0, 0.0};
constexpr auto kStopTimeout = milliseconds(400);

class Stop : public SimTest {
 protected:
  void SetUp() override {
    SimTest::SetUp();
    client_.turntable.stop_timeout = kStopTimeout;
    turntable_ = std::make_unique<ModbusTurntable>(client_);
    turntable_->connect();
    turntable_->enable();
    turntable_->home();
    wait_homed(*turntable_, seconds(5));
  }
  void TearDown() override {
    turntable_.reset();  // its destructor's stop, while the server (if any) is still there
    SimTest::TearDown();
  }
  void start_a_long_move() {
    turntable_->move_to(kFarAway);
    ASSERT_TRUE(sim_->any_axis_moving());
  }
  std::unique_ptr<ModbusTurntable> turntable_;
};

TEST_F(Stop, ConfirmedStopReturnsTrueWithTheTableAtRest) {
  start_a_long_move();
  EXPECT_TRUE(turntable_->stop());
  EXPECT_FALSE(sim_->any_axis_moving());
  ASSERT_TRUE(sim_->last_command());
  EXPECT_EQ(sim_->last_command()->name, "stop");
}

TEST_F(Stop, IsRetriedOnFreshConnectionsUntilTheDeviceConfirmsIt) {
  client_.turntable.stop_timeout = seconds(5);
  ModbusTurntable turntable(client_);
  start_a_long_move();
  const auto before = sim_->requests_served();
  sim_->inject(parse_fault("drop@0x5"));  // the next five requests vanish
  EXPECT_TRUE(turntable.stop());
  EXPECT_FALSE(sim_->any_axis_moving());
  EXPECT_LT(sim_->true_attitude().phi_deg, kFarAway.phi_deg - 100.0);  // stopped mid-move
  EXPECT_GE(sim_->requests_served(), before + 6);  // five dropped, then the stop and its check
  EXPECT_EQ(sim_->last_command()->name, "stop");
}

TEST_F(Stop, GivesUpWithinTheStopTimeoutWhenEveryRequestIsDropped) {
  start_a_long_move();
  sim_->inject(parse_fault("drop@0x1000000"));
  const auto begin = Clock::now();
  EXPECT_FALSE(turntable_->stop());
  const auto took = Clock::now() - begin;
  // It kept trying (backoffs are at most 200 ms) and ended within the timeout plus about one
  // response timeout (150 ms here) and scheduling slack.
  EXPECT_GE(took, kStopTimeout - milliseconds(200));
  EXPECT_LT(took, kStopTimeout + milliseconds(600));
  EXPECT_TRUE(sim_->any_axis_moving());  // nothing got through
}

TEST_F(Stop, GivesUpWithinTheStopTimeoutWhenTheServerIsGone) {
  start_a_long_move();
  sim_.reset();  // the server disappears mid-move
  const auto begin = Clock::now();
  EXPECT_FALSE(turntable_->stop());  // noexcept: an answer, not an exception
  EXPECT_LT(Clock::now() - begin, kStopTimeout + milliseconds(600));
  EXPECT_THROW(turntable_->status(), DeviceError);
}

// A wait that the caller interrupts (Ctrl-C, an operator's abort) stops the table first.
TEST_F(Stop, AnExceptionFromOnPollStopsHomingAndPropagatesWithinAPollPeriod) {
  turntable_->move_to({170.0, 0.0, 0.0});
  wait_in_position(*turntable_, {170.0, 0.0, 0.0}, seconds(5));
  // 170 deg back (the short way home) at 15 deg/s: 11 simulated seconds, 0.45 real ones.
  turntable_->home();
  struct Abort {};
  const auto poll = milliseconds(100);
  int polls = 0;
  Clock::time_point thrown;
  try {
    wait_homed(*turntable_, seconds(10), poll, [&] {
      if (++polls < 3) return;
      thrown = Clock::now();
      throw Abort{};
    });
    FAIL() << "homing ended without the abort";
  } catch (const Abort&) {
    EXPECT_LT(Clock::now() - thrown, poll);  // the stop included
  }
  EXPECT_FALSE(sim_->any_axis_moving());
  EXPECT_EQ(sim_->last_command()->name, "stop");
  EXPECT_GT(sim_->true_attitude().phi_deg, 10.0);  // stopped on its way home
  EXPECT_FALSE(turntable_->status().all_homed());
}

TEST_F(Stop, OnPollRunsAtEveryPollOfAMove) {
  turntable_->move_to({90.0, 0.0, 0.0});
  int polls = 0;
  wait_in_position(*turntable_, {90.0, 0.0, 0.0}, seconds(5), milliseconds(5), [&] { ++polls; });
  EXPECT_GT(polls, 1);
}

}  // namespace
}  // namespace rig::drivers
