// The HTML report's section of a fit across temperature (issue 31): each coefficient plotted
// against temperature with its uncertainty, from app::thermal_rows. Private to rig/app.
#pragma once

#include "rig/app/common/html.h"
#include "rig/solver/fit.h"

namespace rig::app::internal {

// Nothing for a fit at one temperature.
void section_thermal(Html& h, const solver::FitResult& r);

}  // namespace rig::app::internal
