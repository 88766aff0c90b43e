// The text of a designed procedure: a normal procedure file (docs/procedures.md), and the
// comments at its head that give the prediction and the design's provenance.
#pragma once

#include <string>

#include "rig/app/design/design.h"

namespace rig::app::internal {

// The procedure's keys and attitudes, as `rig validate` reads them back.
std::string design_body(const procedures::Procedure& procedure);

// The comment block: how it was designed (the request, the rig, the search) and what it
// predicts (as `rig validate` prints it).
std::string design_header(const DesignChoice& choice, const procedures::Design& design,
                          const PredictedUncertainty& predicted,
                          const std::string& software_version);

}  // namespace rig::app::internal
