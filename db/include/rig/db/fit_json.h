// The stored form of a fit (and of `rig report --format json`): FitOptions and FitResult to and
// from JSON. Lossless for every field, so that a stored fit prints exactly as when it was made.
#pragma once

#include <nlohmann/json.hpp>

#include "rig/solver/fit.h"

namespace rig::db {

nlohmann::json to_json(const solver::FitOptions& options);
// with_readings false: without the per-reading results (the "readings" member left out),
// for a fit whose store makes them again from the session's readings.
nlohmann::json to_json(const solver::FitResult& result, bool with_readings = true);
// One element of the result's "readings" (for a writer that streams them one at a time).
nlohmann::json to_json(const solver::ReadingResult& reading);
solver::FitOptions fit_options_from_json(const nlohmann::json& json);
solver::FitResult fit_result_from_json(const nlohmann::json& json);

}  // namespace rig::db
