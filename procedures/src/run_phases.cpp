#include "rig/procedures/run_engine.h"

namespace rig::procedures {

std::vector<RunPhase> run_phases(const Plan& plan) {
  std::vector<RunPhase> phases;
  for (const auto& p : plan.phases) {
    RunPhase run;
    run.phase = p.phase;
    for (const auto& step : p.steps) {
      run.attitudes.push_back(step.target);
      run.commands.push_back(step.commanded);
    }
    if (!p.steps.empty())
      run.estimated_step_seconds = p.total.total_s() / static_cast<double>(p.steps.size());
    phases.push_back(std::move(run));
  }
  return phases;
}

}  // namespace rig::procedures
