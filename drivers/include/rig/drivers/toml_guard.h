// The shape of a TOML file, checked before toml++ sees it. toml++ recurses once per nesting
// level and per dotted-key segment, so an 80 KB header of 40 000 segments overflows the stack
// (issue 10); profiles, procedures, truth and orthogonality files all go through this first.
// The limits are far beyond anything a rig file needs.
#pragma once

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

namespace rig::drivers {

inline constexpr std::size_t kMaxTomlBytes = 4 * 1024 * 1024;
inline constexpr int kMaxTomlNesting = 32;      // arrays and inline tables inside each other
inline constexpr int kMaxTomlKeySegments = 32;  // a.b.c is 3

struct TomlShapeProblem {
  int line = 0;  // 1-based; 0 for the file as a whole
  std::string message;
};

// The first limit the text breaks, if any. Strings and comments are skipped as TOML defines
// them; anything else malformed is left for the parser to report.
std::optional<TomlShapeProblem> check_toml_shape(std::string_view text);

// The text of a rig file, read no further than kMaxTomlBytes + 1 bytes: check_toml_shape then
// refuses a larger one, and a device or pipe that never ends (`rig validate /dev/zero` read
// until memory ran out, issue 24) is not read on.
std::string read_toml_text(std::istream& in);

}  // namespace rig::drivers
