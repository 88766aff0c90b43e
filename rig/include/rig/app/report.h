// The report model: what a fit report says, read by every renderer (text in rig/cli, JSON here,
// HTML in the web front end). Renderers format; they compute nothing (STYLE.md, 14).
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "rig/db/store.h"

namespace rig::app {

struct Report {
  db::SessionRecord session;
  db::FitRecord fit;
};

// The session's given fit, else its latest. Throws db::NotFound.
Report load_report(const db::Store& store, int64_t session_id,
                   std::optional<int64_t> fit_id = std::nullopt);

// The JSON renderer: {"session", "fit" (null when not stored), "status", "reasons",
// "accepted_by", "accepted_at", "created", "options", "result"}.
nlohmann::json report_json(const Report& report);

}  // namespace rig::app
