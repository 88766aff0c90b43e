// A run as `rig run` makes it (plan, session, engine, the run's fit) on a simulator of the
// test's own options, on an ephemeral port of 127.0.0.1, stopped by its handle.
#pragma once

#include <cstdint>
#include <string>

#include "rig/app/run/run.h"
#include "rig/drivers/simulator.h"

namespace rig::app::testing {

struct SimulatedRun {
  int64_t session = 0;
  RunResult result;
};

inline SimulatedRun run_on_simulator(db::Store& store, drivers::SimOptions options,
                                     const std::string& procedure_file) {
  struct Silent final : RunObserver {
    void progress(const procedures::Progress&) override {}
    void note(const std::string&) override {}
  };
  options.port = 0;
  drivers::Simulator sim(options);
  sim.start();
  drivers::RigProfile profile = options.profile;
  drivers::apply_endpoint(profile, "127.0.0.1:" + std::to_string(sim.port()));
  const RunPlan plan = plan_run(procedure_file, profile);
  SimulatedRun out;
  out.session = create_run_session(store, plan, {});
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  Silent silent;
  out.result = execute_run(store, out.session, plan, {true, options.speed}, op, stop, silent);
  return out;
}

}  // namespace rig::app::testing
