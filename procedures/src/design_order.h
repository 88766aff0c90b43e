// The phase order of a paired design (issue 27): two tours, or both phases at each attitude
// when the profile's fixture switches in seconds and that is faster.
#pragma once

#include <optional>
#include <string>

#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"

namespace rig::procedures::internal {

// check_plan() of `procedure` by phase and, when its phases switch a fixture that states a
// switch time, per attitude too; `procedure.phase_order` is left as the faster one's. None when
// the procedure does not plan or predict.
std::optional<Plan> faster_order(Procedure& procedure, const drivers::RigProfile& profile);

// Which order `procedure` has and why, with both orders' rig times when both were possible.
std::string order_reason(const Procedure& procedure, const drivers::RigProfile& profile);

}  // namespace rig::procedures::internal
