// A simulator on a free loopback port, started in-process, and a client profile pointing at it.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/profile.h"
#include "rig/drivers/simulator.h"

namespace rig::drivers::testing {

inline constexpr double kSpeed = 25.0;  // simulated seconds per real second

class SimTest : public ::testing::Test {
 protected:
  void SetUp() override { start(load_default_profile()); }

  // The simulator serving `profile` (faults and status cycle as given), the client pointing at
  // it with tight timeouts.
  void start(const RigProfile& profile, std::vector<FaultSpec> faults = {},
             std::chrono::milliseconds status_refresh = std::chrono::milliseconds(0),
             MagneticTruth truth = default_truth()) {
    sim_.reset();
    SimOptions options;
    options.profile = profile;
    options.truth = std::move(truth);
    options.port = 0;
    options.speed = kSpeed;
    options.seed = 42;
    options.faults = std::move(faults);
    options.status_refresh = status_refresh;
    sim_ = std::make_unique<Simulator>(options);
    sim_->start();
    client_ = profile;
    apply_endpoint(client_, "127.0.0.1:" + std::to_string(sim_->port()));
    client_.connection.response_timeout = std::chrono::milliseconds(150);
    client_.connection.retries = 2;
    client_.connection.retry_backoff = std::chrono::milliseconds(2);
    // A driver destroyed after the server (TearDown's order) stops the table in vain; this
    // bounds how long it keeps trying.
    client_.turntable.stop_timeout = std::chrono::milliseconds(500);
  }
  void TearDown() override { sim_.reset(); }

  // Mean of n readings of magnetometer `slot` (its own driver, as the client reaches it), less
  // that slot's truth where the table is.
  Eigen::Vector3d slot_mean_error(std::size_t slot, int n) {
    auto m = make_magnetometer(slot_profile(client_, slot));
    m->connect();
    const Eigen::Vector3d truth = sim_->expected_field(slot, sim_->true_attitude(), false);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const auto r = m->read();
      sum += Eigen::Vector3d(r.field_nt[0], r.field_nt[1], r.field_nt[2]);
    }
    return sum / n - truth;
  }

  std::unique_ptr<Simulator> sim_;
  RigProfile client_;
};

}  // namespace rig::drivers::testing
