// How well a set of attitudes determines the model (plan.h, DesignCheck).
#pragma once

#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

// Errors: too few distinct fit attitudes for the model, a degenerate design. Warnings: a
// condition number above the procedure's fit.condition_warning.
DesignCheck check_design(const Procedure& procedure, const std::vector<PlannedAttitude>& attitudes,
                         const drivers::RigProfile& profile, Problems& errors, Problems& warnings);

}  // namespace rig::procedures::internal
