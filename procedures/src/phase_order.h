// The procedure's `order` (issue 27, procedure.h PhaseOrder): read, checked against the rig,
// and planned. Kept apart from plan.cpp so that the planner's shared loop has one hook.
#pragma once

#include <optional>

#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

// The phase's steps in run order from `start`, with its totals, and the revisits of
// `revisit` among them when the procedure has them (plan.cpp).
PhasePlan plan_phase(const Procedure& procedure, const std::vector<PlannedAttitude>& attitudes,
                     const Phase& phase, const drivers::Attitude& start,
                     const AxisLimitsSet& limits, const std::optional<PlannedAttitude>& revisit);

// Per attitude: a fixture that switches in seconds, two phases or more, no prompt.
void check_phase_order(const Procedure& procedure, const drivers::RigProfile& profile,
                       Problems& errors);

// `plan.phases` holds the first phase's plan (per attitude) or every phase's (by phase):
// adds the other phases of a per-attitude plan (the same steps, no moves) and, where the
// profile states a switch time, each step's wait for the fixture beyond its move and settling.
void plan_phase_order(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan);

// The wait for a fixture switched as a step begins: the switch runs while the table moves and
// settles, so only what is left of it after them counts.
double switch_wait_s(double switch_s, const TimeEstimate& step);

}  // namespace rig::procedures::internal
