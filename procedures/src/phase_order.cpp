#include "phase_order.h"

#include <algorithm>

#include "parse_parts.h"

namespace rig::procedures {

const char* to_string(PhaseOrder order) {
  return order == PhaseOrder::kPerAttitude ? "per-attitude" : "by-phase";
}

}  // namespace rig::procedures

namespace rig::procedures::internal {

void read_phase_order(Fields& top, Procedure& procedure) {
  const auto order = top.string("order");
  if (!order) return;
  procedure.lines["order"] = top.key_line("order");
  if (*order == "by-phase")
    procedure.phase_order = PhaseOrder::kByPhase;
  else if (*order == "per-attitude")
    procedure.phase_order = PhaseOrder::kPerAttitude;
  else
    top.error("order", "must be \"by-phase\" or \"per-attitude\", not \"" + *order + "\"");
}

void check_phase_order(const Procedure& procedure, const drivers::RigProfile& profile,
                       Problems& errors) {
  if (procedure.phase_order != PhaseOrder::kPerAttitude) return;
  const int line = procedure.line_of("order");
  if (procedure.phases.size() < 2)
    errors.add(line, "order = \"per-attitude\" needs two phases or more (this procedure has " +
                         std::to_string(procedure.phases.size()) + ")");
  bool switches = false;
  for (const Phase& phase : procedure.phases) {
    if (phase.prompt)
      errors.add(phase.line, "phase '" + phase.name +
                                 "' asks the operator to confirm, which order = \"per-attitude\" "
                                 "would do at every attitude: switch it with a fixture output, "
                                 "or use order = \"by-phase\"");
    switches = switches || !phase.fixture_outputs.empty();
  }
  if (switches && !profile.fixture.switch_s)
    errors.add(line, "order = \"per-attitude\" switches the fixture at every attitude, and rig '" +
                         profile.name +
                         "' states no [fixture] switch_s (a manual fixture): state how long its "
                         "switch takes, or use order = \"by-phase\"");
}

double switch_wait_s(double switch_s, const TimeEstimate& step) {
  return std::max(0.0, switch_s - step.move_s - step.settle_s);
}

namespace {

void add_switch_wait(PhasePlan& phase, std::size_t step, double switch_s) {
  TimeEstimate& e = phase.steps.at(step).estimate;
  e.switch_s = switch_wait_s(switch_s, e);
  phase.total.switch_s += e.switch_s;
}

}  // namespace

void plan_phase_order(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan) {
  const double switch_s = profile.fixture.switch_s.value_or(0.0);
  if (procedure.phase_order == PhaseOrder::kByPhase) {
    // A phase's outputs are set before its first move.
    for (PhasePlan& phase : plan.phases) {
      if (switch_s > 0 && !phase.phase.fixture_outputs.empty() && !phase.steps.empty())
        add_switch_wait(phase, 0, switch_s);
    }
    return;
  }
  if (plan.phases.empty()) return;
  const PhasePlan tour = plan.phases.front();
  // The other phases stand where the first one moved to: no move, the settle dwell again (the
  // engine holds in position for it as after any move), the samples.
  for (std::size_t k = 1; k < procedure.phases.size(); ++k) {
    PhasePlan phase{procedure.phases[k], tour.start, tour.steps, {}, tour.as_written_move_s};
    for (PlanStep& step : phase.steps) step.estimate.move_s = 0;
    for (const PlanStep& step : phase.steps) phase.total += step.estimate;
    plan.phases.push_back(std::move(phase));
  }
  if (switch_s <= 0) return;
  for (PhasePlan& phase : plan.phases) {
    if (phase.phase.fixture_outputs.empty()) continue;
    for (std::size_t i = 0; i < phase.steps.size(); ++i) add_switch_wait(phase, i, switch_s);
  }
}

}  // namespace rig::procedures::internal
