// Small helpers every command uses to print: results on stdout, logs on stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "rig/db/store.h"

namespace rig::cli {

// Opens the store named by --db (creating it for commands that write).
db::Store open_store(const GlobalOptions& global, bool write);

// Prints one JSON object on stdout, newline-terminated.
void print_json(const nlohmann::json& json);

// Fixed-point with the given decimals; "-" for an absent value.
std::string fixed(double value, int decimals);

}  // namespace rig::cli
