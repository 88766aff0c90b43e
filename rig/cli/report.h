// The fit report: text for people, JSON for programs (`rig fit`, `rig report`).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "rig/db/store.h"

namespace rig::cli {

void print_report_text(std::ostream& out, const db::SessionRecord& session,
                       const db::FitRecord& fit);
nlohmann::json report_json(const db::SessionRecord& session, const db::FitRecord& fit);

}  // namespace rig::cli
