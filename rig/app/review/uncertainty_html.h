// The HTML report's "Predicted beside achieved" section (issue 27), from the report model.
#pragma once

#include "rig/app/common/html.h"
#include "rig/app/review/uncertainty.h"

namespace rig::app::internal {

void section_uncertainty(Html& h, const UncertaintyCheck& check);

}  // namespace rig::app::internal
