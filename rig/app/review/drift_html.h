// The HTML report's section on the lab field's drift (issue 28): which correction the fit
// applied, its table with and without it, and the drift timeline. Private to rig/app.
#pragma once

#include "rig/app/common/html.h"
#include "rig/app/review/report.h"

namespace rig::app::internal {

// Nothing for a fit without a drift record whose session logged no reference.
void section_drift(Html& h, const Report& report, const db::Store& store);

}  // namespace rig::app::internal
