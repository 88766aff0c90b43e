// The run engine against the simulator over a real Modbus TCP connection on 127.0.0.1: the
// simulator serves the shipped profile on a free port, the engine drives the real drivers.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "process.h"
#include "rig/db/store.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig/procedures/run_engine.h"

namespace rig::testing {

inline constexpr double kSpeed = 40.0;  // simulated seconds per real second

// How the simulated device behaves beyond its profile (SimOptions).
struct SimDevice {
  std::string profile_file;  // empty: the shipped default profile
  std::chrono::milliseconds status_refresh{0};
  bool wrap_continuous = false;
  double speed = kSpeed;  // 1: the rig's own time, for what a person waits for (issue 26)
  drivers::LabDriftOptions drift{};  // the lab field's drift (issue 28)
};

class EngineOnSimulator : public ::testing::Test {
 protected:
  void SetUp() override { start_simulator({}); }

  void start_simulator(std::vector<drivers::FaultSpec> faults,
                       drivers::MagneticTruth truth = drivers::default_truth(),
                       const SimDevice& device = SimDevice()) {
    sim_.reset();
    drivers::SimOptions options;
    options.truth = std::move(truth);
    options.profile = device.profile_file.empty() ? drivers::load_default_profile()
                                                  : drivers::load_profile(device.profile_file);
    options.status_refresh = device.status_refresh;
    options.wrap_continuous = device.wrap_continuous;
    options.drift = device.drift;
    options.port = 0;
    options.speed = device.speed;
    speed_ = device.speed;
    options.seed = 7;
    options.faults = std::move(faults);
    sim_ = std::make_unique<drivers::Simulator>(options);
    sim_->start();
    profile_ = options.profile;
    drivers::apply_endpoint(profile_, "127.0.0.1:" + std::to_string(sim_->port()));
  }

  procedures::Procedure procedure(const std::string& name) const {
    return procedures::load_procedure(std::string(RIG_PROCEDURES_DIR) + "/" + name);
  }

  // A procedure planned against the simulator's profile, with a new session to run it in.
  struct Prepared {
    procedures::Procedure procedure;
    procedures::Plan plan;
    int64_t session = 0;
  };
  Prepared prepare(const std::string& name) {
    Prepared p{procedure(name), {}, 0};
    plan_sampling_ = procedures::sampling_rule(p.procedure, profile_);
    p.plan = procedures::plan(p.procedure, profile_);
    p.session = new_session(p.procedure);
    return p;
  }

  int64_t new_session(const procedures::Procedure& proc) {
    db::NewSession s;
    s.source = "run";
    s.procedure = proc.text;
    s.rig_profile = profile_.text;
    s.tool_version = "test";
    return store_.create_session(s);
  }

  procedures::RunOutcome run(int64_t session, const procedures::Plan& plan,
                             const procedures::StopRequest& stop,
                             std::function<void(const procedures::Progress&)> on_progress = {}) {
    auto turntable = drivers::make_turntable(profile_);
    auto magnetometer = drivers::make_magnetometer(profile_);
    auto fixture = drivers::make_fixture(profile_);
    procedures::RunOptions options;
    options.sampling = plan_sampling_;
    options.time_scale = speed_;  // the engine keeps the simulator's time
    options.fixture_switch = procedures::fixture_switch_time(profile_);
    options.on_progress = std::move(on_progress);
    procedures::UnattendedOperator op;
    procedures::RunEngine engine({*turntable, *magnetometer, fixture.get()}, store_, options, op,
                                 stop);
    return engine.run(session, procedures::run_phases(plan));
  }

  // Whether the simulated table is standing still, read through a fresh connection.
  bool table_stopped() {
    drivers::ModbusTurntable turntable(profile_);
    turntable.connect();
    return !turntable.status().any_moving();
  }

  TempDir dir_;
  db::Store store_{dir_ / "rig.db"};
  std::unique_ptr<drivers::Simulator> sim_;
  drivers::RigProfile profile_;
  procedures::SamplingRule plan_sampling_;
  double speed_ = kSpeed;
};

}  // namespace rig::testing
