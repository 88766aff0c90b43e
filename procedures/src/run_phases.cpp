#include "rig/procedures/run_engine.h"

namespace rig::procedures {

std::vector<RunPhase> run_phases(const Plan& plan) {
  std::vector<RunPhase> phases;
  for (const auto& p : plan.phases) {
    RunPhase run;
    run.phase = p.phase;
    for (const auto& step : p.steps) run.attitudes.push_back(step.target);
    phases.push_back(std::move(run));
  }
  return phases;
}

SamplingRule sampling_rule(const Procedure& procedure, const drivers::RigProfile& profile) {
  SamplingRule rule = procedure.sampling;
  if (!rule.max_stddev_nT) rule.max_stddev_nT = profile.magnetometer.max_sample_std_nT;
  return rule;
}

void check_rig(const RunDevices& devices) {
  devices.turntable.connect();
  devices.magnetometer.connect();
  if (devices.fixture) devices.fixture->connect();
  // One read of each: the unit answers, the registers exist.
  static_cast<void>(devices.turntable.status());
  static_cast<void>(devices.magnetometer.read());
}

}  // namespace rig::procedures
