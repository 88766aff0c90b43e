// The planner's side of revisits (revisits.h): which attitude is revisited. Private.
#pragma once

#include <optional>
#include <vector>

#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

// The attitude `[drift]` revisits (`revisit`, else the first in written order), or none when
// the procedure has no revisits or an error was recorded: no such label, or a label of the
// procedure's own that reads as a revisit's.
std::optional<PlannedAttitude> revisit_attitude(const Procedure& procedure,
                                                const std::vector<PlannedAttitude>& attitudes,
                                                Problems& errors);

// What the revisits of `revisit` add to the phases' plans.
RevisitSummary summarise_revisits(const PlannedAttitude& revisit, const Procedure& procedure,
                                  const std::vector<PhasePlan>& phases);

}  // namespace rig::procedures::internal
