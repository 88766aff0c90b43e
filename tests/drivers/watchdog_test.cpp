// Issue 10: the controller's watchdog and rig's heartbeat, against the simulator over Modbus TCP
// on 127.0.0.1. The watchdog's period is real time, so these tests use a short one.
#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rig/drivers/errors.h"
#include "rig/drivers/heartbeat.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"
#include "sim_fixture.h"

namespace rig::drivers {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// Short for quick tests, long enough that a loaded test machine's scheduling (a beat is due every
// 75 ms, and may be 225 ms late) does not trip it.
constexpr auto kPeriod = milliseconds(300);
constexpr Attitude kFarAway{3000.0, 0.0, 0.0};  // 4 real seconds of the heading at kSpeed

// A raw client of the simulator, as a third party (or a hung rig) would be.
class RawClient {
 public:
  explicit RawClient(int port) : ctx_(modbus_new_tcp("127.0.0.1", port)) {
    modbus_set_slave(ctx_.get(), 1);
    EXPECT_EQ(modbus_connect(ctx_.get()), 0) << modbus_strerror(errno);
  }
  void write(int address, std::uint16_t value) {
    EXPECT_EQ(modbus_write_register(ctx_.get(), address, value), 1) << modbus_strerror(errno);
  }
  std::uint16_t read(int address) {
    std::uint16_t value = 0;
    EXPECT_EQ(modbus_read_registers(ctx_.get(), address, 1, &value), 1) << modbus_strerror(errno);
    return value;
  }

 private:
  struct Deleter {
    void operator()(modbus_t* ctx) const {
      modbus_close(ctx);
      modbus_free(ctx);
    }
  };
  std::unique_ptr<modbus_t, Deleter> ctx_;
};

RigProfile with_watchdog_period(RigProfile profile) {
  EXPECT_TRUE(profile.turntable.watchdog) << "the default profile has a watchdog";
  if (profile.turntable.watchdog) profile.turntable.watchdog->period = kPeriod;
  return profile;
}

class Watchdog : public ::testing::Test {
 protected:
  void SetUp() override {
    SimOptions options;
    options.profile = with_watchdog_period(load_default_profile());
    options.port = 0;
    options.speed = testing::kSpeed;
    options.seed = 7;
    options.on_event = [this](const std::string& e) {
      std::lock_guard lock(events_mutex_);
      events_.push_back(e);
    };
    sim_ = std::make_unique<Simulator>(options);
    sim_->start();
    client_ = with_watchdog_period(load_default_profile());
    apply_endpoint(client_, "127.0.0.1:" + std::to_string(sim_->port()));
    client_.connection.response_timeout = milliseconds(150);
    client_.connection.retries = 2;
    client_.connection.retry_backoff = milliseconds(2);
    turntable_ = std::make_unique<ModbusTurntable>(client_);
    turntable_->enable();
    turntable_->home();
    wait_homed(*turntable_, seconds(5));
  }
  void TearDown() override {
    turntable_.reset();
    sim_.reset();
  }
  int watchdog_register() const { return client_.turntable.watchdog->counter.address; }
  std::vector<std::string> events() {
    std::lock_guard lock(events_mutex_);
    return events_;
  }

  std::unique_ptr<Simulator> sim_;
  RigProfile client_;
  std::unique_ptr<ModbusTurntable> turntable_;
  std::mutex events_mutex_;
  std::vector<std::string> events_;
};

TEST_F(Watchdog, HeartbeatKeepsTheTableRunningThroughAMoveLongerThanThePeriod) {
  Heartbeat heartbeat(client_);
  EXPECT_TRUE(heartbeat.enabled());
  heartbeat.start();
  // 1440 deg at 30 deg/s: 48 simulated seconds, about two real ones, six periods.
  const auto begin = Clock::now();
  turntable_->move_to({1440.0, 0.0, 0.0});
  const TurntableStatus s = wait_in_position(*turntable_, {1440.0, 0.0, 0.0}, seconds(10));
  EXPECT_GT(Clock::now() - begin, 3 * kPeriod);
  EXPECT_FALSE(s.fault);
  EXPECT_TRUE(events().empty());
}

TEST_F(Watchdog, OneBeatThenSilenceStopsTheAxesMidMoveWithTheWatchdogFault) {
  turntable_->move_to(kFarAway);
  RawClient hung(sim_->port());
  hung.write(watchdog_register(), 1);  // armed, then never again
  const auto armed = Clock::now();
  try {
    wait_in_position(*turntable_, kFarAway, seconds(10), milliseconds(5));
    FAIL() << "the move ended without the watchdog";
  } catch (const DeviceFault& e) {
    const auto after = Clock::now() - armed;
    EXPECT_EQ(e.fault_code(), kWatchdogFaultCode);
    EXPECT_GE(after, kPeriod - milliseconds(5));
    EXPECT_LT(after, kPeriod + milliseconds(300));
  }
  EXPECT_FALSE(sim_->any_axis_moving());
  EXPECT_LT(sim_->true_attitude().phi_deg, kFarAway.phi_deg - 100.0);
  ASSERT_EQ(events().size(), 1u);
  EXPECT_EQ(events()[0], "watchdog: no heartbeat within 300 ms; every axis stopped, fault 0x57");
  turntable_->reset_fault();  // cleared as any fault
  EXPECT_FALSE(turntable_->status().fault);
}

TEST_F(Watchdog, DestroyingAHeartbeatDisarmsIt) {
  {
    Heartbeat heartbeat(client_);
    heartbeat.start();
    std::this_thread::sleep_for(kPeriod);
  }
  RawClient observer(sim_->port());
  EXPECT_EQ(observer.read(watchdog_register()), 0);
  std::this_thread::sleep_for(3 * kPeriod);
  EXPECT_FALSE(turntable_->status().fault);
  EXPECT_TRUE(events().empty());
}

TEST_F(Watchdog, HeartbeatCountsUpAndNeverWritesZeroWhileRunning) {
  Heartbeat heartbeat(client_);
  heartbeat.start();
  RawClient observer(sim_->port());
  const std::uint16_t first = observer.read(watchdog_register());
  std::this_thread::sleep_for(kPeriod);
  const std::uint16_t later = observer.read(watchdog_register());
  EXPECT_NE(first, 0);
  EXPECT_GE(later, first + 3);  // at least every period / 4
}

TEST_F(Watchdog, HeartbeatThatCannotConnectThrowsAConnectionError) {
  turntable_.reset();
  sim_.reset();
  Heartbeat heartbeat(client_);
  EXPECT_THROW(heartbeat.start(), ConnectionError);
}

TEST_F(Watchdog, HeartbeatOutlivesItsServerWithoutCrashing) {
  auto heartbeat = std::make_unique<Heartbeat>(client_);
  heartbeat->start();
  turntable_.reset();
  sim_.reset();
  std::this_thread::sleep_for(kPeriod);  // its writes fail, silently
  heartbeat.reset();                     // and so does its disarm
}

TEST(Heartbeat, WithoutAWatchdogInTheProfileItDoesNothing) {
  RigProfile profile = load_default_profile();
  profile.turntable.watchdog.reset();
  apply_endpoint(profile, "127.0.0.1:1");  // nothing listens: it must not even try
  Heartbeat heartbeat(profile);
  EXPECT_FALSE(heartbeat.enabled());
  EXPECT_NO_THROW(heartbeat.start());
}

}  // namespace
}  // namespace rig::drivers
