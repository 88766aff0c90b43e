#include "design_order.h"

#include <algorithm>
#include <cstdio>

namespace rig::procedures::internal {

namespace {

bool switchable(const Procedure& procedure, const drivers::RigProfile& profile) {
  return procedure.phases.size() >= 2 && profile.fixture.switch_s &&
         std::any_of(procedure.phases.begin(), procedure.phases.end(),
                     [](const Phase& p) { return !p.fixture_outputs.empty(); });
}

std::optional<Plan> plan_in(Procedure& procedure, const drivers::RigProfile& profile,
                            PhaseOrder order) {
  procedure.phase_order = order;
  PlanOutcome outcome = check_plan(procedure, profile);
  if (!outcome.plan || !outcome.plan->design.prediction) return std::nullopt;
  return std::move(outcome.plan);
}

}  // namespace

std::optional<Plan> faster_order(Procedure& procedure, const drivers::RigProfile& profile) {
  std::optional<Plan> by_phase = plan_in(procedure, profile, PhaseOrder::kByPhase);
  if (!by_phase || !switchable(procedure, profile)) return by_phase;
  std::optional<Plan> per_attitude = plan_in(procedure, profile, PhaseOrder::kPerAttitude);
  if (per_attitude && per_attitude->total.total_s() < by_phase->total.total_s())
    return per_attitude;
  procedure.phase_order = PhaseOrder::kByPhase;
  return by_phase;
}

std::string order_reason(const Procedure& procedure, const drivers::RigProfile& profile) {
  if (procedure.phases.size() < 2) return "one phase: one tour";
  if (!switchable(procedure, profile))
    return "by-phase (two tours): rig '" + profile.name +
           "' states no [fixture] switch_s, so its fixture is switched by hand, once";
  Procedure other = procedure;
  const std::optional<Plan> by_phase = plan_in(other, profile, PhaseOrder::kByPhase);
  const std::optional<Plan> per_attitude = plan_in(other, profile, PhaseOrder::kPerAttitude);
  char switch_s[32];
  std::snprintf(switch_s, sizeof switch_s, "%g", *profile.fixture.switch_s);
  const std::string times = by_phase && per_attitude
                                ? " (one tour " + format_duration(per_attitude->total.total_s()) +
                                      ", two tours " + format_duration(by_phase->total.total_s()) +
                                      ", the fixture switching in " + switch_s + " s)"
                                : std::string();
  if (procedure.phase_order == PhaseOrder::kPerAttitude)
    return "per-attitude (one tour): faster than two tours" + times +
           ", and each reading's reference taken at the same visit";
  return "by-phase (two tours): not slower than one tour" + times;
}

}  // namespace rig::procedures::internal
