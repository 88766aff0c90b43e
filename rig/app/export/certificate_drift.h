// The certificate's drift correction (issue 28, item 5): the correction it states, and the
// reference magnetometer's own noise as a term of its uncertainty budget (docs/certificate.md).
// Private to rig/app.
#pragma once

#include <string>

#include "rig/app/export/certificate.h"
#include "rig/solver/fit.h"

namespace rig::app::internal {

// Sets c.drift and c.drift_U_nT, and combines the term into the offsets' and the results' U.
// Call once the correction and the results are made.
void add_drift_term(const solver::FitResult& r, Certificate& c);

// What the page says of the term after the statement ("" without one).
std::string drift_term_text(const Certificate& c);

}  // namespace rig::app::internal
