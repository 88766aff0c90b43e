// The plan's side of a batch (plan.cpp's hook, issue 29): how long a step's sampling takes when
// every magnetometer of the profile is read at each tick, from the procedure's rate and the
// requests the reads need (magnetometer_bus.h), and a warning when the reads outlast a tick.
#pragma once

#include "rig/procedures/plan.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

void plan_batch_sampling(const Procedure& procedure, const drivers::RigProfile& profile, Plan& plan,
                         Problems& warnings);

}  // namespace rig::procedures::internal
