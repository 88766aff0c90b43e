// The text renderer of the report model (rig/app/report.h): `rig fit`, `rig report`, `rig run`.
#pragma once

#include <ostream>

#include "rig/app/report.h"

namespace rig::cli {

void print_report_text(std::ostream& out, const app::Report& report);

}  // namespace rig::cli
