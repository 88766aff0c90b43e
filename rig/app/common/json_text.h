// JSON text written directly, byte for byte as nlohmann's dump writes the same values (issue
// 25): the per-reading part of a report of 10^6 readings, where a DOM per element and its dump
// took most of the time. Private to rig/app.
#pragma once

#include <string>
#include <string_view>

namespace rig::app::internal {

// A number as db's fit JSON holds it (rig/db/fit_json.h): a finite double as nlohmann dumps
// it, NaN and the infinities as the strings "NaN", "Infinity", "-Infinity".
void append_json_number(std::string& out, double value);
// A string as nlohmann dumps it (quoted, escaped; invalid UTF-8 throws its type_error 316).
void append_json_string(std::string& out, std::string_view text);

}  // namespace rig::app::internal
