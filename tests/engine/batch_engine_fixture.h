// The engine running a batch (issue 29) against the simulator over Modbus TCP on loopback: a
// profile of several magnetometers served, a session per slot, the engine driving them all.
#pragma once

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "batch_profile.h"
#include "engine_fixture.h"
#include "rig/drivers/magnetometer_bus.h"

namespace rig::testing {

class BatchEngine : public EngineOnSimulator {
 protected:
  void SetUp() override {}

  // The simulator serving a profile of `n` sensors, with `faults`.
  void start_batch(int n, std::vector<drivers::FaultSpec> faults = {}) {
    start_profile(batch_profile_text(drivers::load_default_profile().text, n), std::move(faults));
  }
  void start_profile(const std::string& text, std::vector<drivers::FaultSpec> faults = {}) {
    const auto file = dir_ / "batch.toml";
    std::ofstream(file) << text;
    SimDevice device;
    device.profile_file = file.string();
    start_simulator(std::move(faults), drivers::default_truth(), device);
  }

  // A session per slot of `slots` (none: every slot of the profile), grouped as a batch; the
  // first one's is the run's.
  struct Batch {
    procedures::Procedure procedure;
    procedures::Plan plan;
    std::vector<int64_t> sessions;
    std::vector<std::size_t> slots;
  };
  Batch prepare_batch(const std::string& name, std::vector<std::size_t> slots = {}) {
    if (slots.empty()) {
      for (std::size_t i = 0; i < profile_.magnetometers.size(); ++i) slots.push_back(i);
    }
    const Prepared p = prepare(name);
    Batch b{p.procedure, p.plan, {p.session}, std::move(slots)};
    for (std::size_t i = 1; i < b.slots.size(); ++i) b.sessions.push_back(new_session(p.procedure));
    return b;
  }

  procedures::RunOutcome run_batch(const Batch& b, const procedures::StopRequest& stop,
                                   std::function<void(const procedures::Progress&)> progress = {},
                                   std::vector<std::string>* notices = nullptr) {
    auto turntable = drivers::make_turntable(profile_);
    auto fixture = drivers::make_fixture(profile_);
    procedures::BatchSensors sensors;
    for (std::size_t i = 0; i < b.sessions.size(); ++i) {
      const std::size_t slot = b.slots[i];
      sensors.push_back({profile_.magnetometers[slot].name, "SN-" + std::to_string(slot + 1),
                         b.sessions[i], std::nullopt});
    }
    drivers::MagnetometerBus bus(profile_, b.slots);
    procedures::RunOptions options;
    options.sampling = plan_sampling_;
    options.time_scale = speed_;
    options.on_progress = std::move(progress);
    if (notices) options.on_notice = [notices](const std::string& m) { notices->push_back(m); };
    procedures::UnattendedOperator op;
    procedures::RunEngine engine({.turntable = *turntable,
                                  .magnetometer = bus.member(0),
                                  .fixture = fixture.get(),
                                  .batch = &sensors,
                                  .batch_bus = &bus},
                                 store_, options, op, stop);
    return engine.run(b.sessions.front(), procedures::run_phases(b.plan));
  }

  int unstable_steps(int64_t session) {
    int n = 0;
    for (const auto& s : store_.steps(session)) n += s.unstable ? 1 : 0;
    return n;
  }
};

}  // namespace rig::testing
