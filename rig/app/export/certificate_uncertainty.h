// The certificate's predicted beside achieved standard errors (issue 27).
#pragma once

#include "rig/app/common/html.h"
#include "rig/app/export/certificate.h"

namespace rig::app::internal {

// One compact table (a column a parameter: the page stays one A4 sheet) and the 2x flag.
void certificate_uncertainty(Html& h, const Certificate& c);

}  // namespace rig::app::internal
