#include "rig/procedures/run_engine.h"
#include "rig/procedures/temperature_points.h"

namespace rig::procedures {

std::vector<RunPhase> run_phases(const Plan& plan) {
  std::vector<RunPhase> phases;
  if (plan.phase_order == PhaseOrder::kPerAttitude && !plan.phases.empty()) {
    // At each attitude every phase in turn, a run phase of one step each: the engine sets the
    // fixture as each starts, and a resume skips the ones stored, whichever phase it stopped in.
    for (std::size_t i = 0; i < plan.phases.front().steps.size(); ++i) {
      for (const auto& p : plan.phases) phases.push_back({p.phase, {p.steps.at(i).target}, {}});
    }
  } else {
    for (const auto& p : plan.phases) {
      RunPhase run;
      run.phase = p.phase;
      for (const auto& step : p.steps) run.attitudes.push_back(step.target);
      phases.push_back(std::move(run));
    }
  }
  if (!plan.temperature) return phases;
  std::vector<RunPhase> at_points;
  for (double point : plan.temperature->points_c) {
    for (RunPhase run : phases) {
      run.temperature_c = point;
      for (auto& a : run.attitudes) a.label = point_label(a.label, point);
      at_points.push_back(std::move(run));
    }
  }
  return at_points;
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
  if (devices.chamber) {
    devices.chamber->connect();
    static_cast<void>(devices.chamber->read());
  }
  // One read of each: the unit answers, the registers exist.
  static_cast<void>(devices.turntable.status());
  static_cast<void>(devices.magnetometer.read());
}

}  // namespace rig::procedures
