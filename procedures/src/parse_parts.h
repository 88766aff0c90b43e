// The parts of parse_procedure(), one per section of the file.
#pragma once

#include "rig/procedures/procedure.h"
#include "toml_fields.h"

namespace rig::procedures::internal {

void read_phases(Fields& top, Procedure& procedure);
void read_sampling(Fields& top, Procedure& procedure);
void read_fit(Fields& top, Procedure& procedure);
void read_lab_field(Fields& top, Procedure& procedure);
void read_acceptance(Fields& top, Procedure& procedure);
void read_temperature(Fields& top, Procedure& procedure);  // parse_temperature.cpp
void read_drift(Fields& top, Procedure& procedure);        // parse_drift.cpp
void read_phase_order(Fields& top, Procedure& procedure);  // phase_order.cpp
// [[attitude]] and [[generate]] in the order written, then [holdout].
void read_attitudes(Fields& top, Procedure& procedure);
// Duplicate labels among `attitudes`, each reported once, at the later one's line.
void check_duplicate_labels(const std::vector<PlannedAttitude>& attitudes, Problems& problems);

}  // namespace rig::procedures::internal
