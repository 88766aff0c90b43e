// Small helpers every command uses to print: results on stdout, logs on stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "rig/app/common/store_access.h"

namespace rig::cli {

// The store named by --db, opened as the command needs it.
db::Store open_store(const GlobalOptions& global, app::StoreAccess access);

// Prints one JSON object on stdout, newline-terminated.
void print_json(const nlohmann::json& json);

// Fixed-point with the given decimals; "-" for an absent value.
std::string fixed(double value, int decimals);

// The shortest text that reads back as `value` (e.g. "25", "0.5").
std::string fixed_trimmed(double value);

}  // namespace rig::cli
