// The plan's side of [temperature] (plan.cpp's hook): the points checked against the profile's
// chamber, the soak rule resolved, and the whole run's estimate.
#pragma once

#include "rig/procedures/plan.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

// Warns when a point's soak, as estimated, takes longer than the procedure's timeout allows.
void plan_temperature(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan,
                      Problems& errors, Problems& warnings);

}  // namespace rig::procedures::internal
