// The one rule for a reading's label (issue 24), applied by every way a label comes in: the CSV
// importer, procedure files, the Store's own API (add_readings, add_step) and rig push. A label
// is shown in tables, pages and exports and is a key centrally (PostgreSQL TEXT, which cannot
// hold a NUL), so it must be text that every one of them keeps as it is.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rig::db {

// Bytes of UTF-8, not characters: room for any sane name in any script.
inline constexpr std::size_t kMaxLabelBytes = 256;

// What is wrong with `label`, as the end of a sentence about it ("is empty", "is not valid
// UTF-8", "has control character U+001B at byte 4", "is 300 bytes long, more than 256"), or
// nothing when it is a label: non-empty, valid UTF-8, no C0 or C1 control
// character (NUL, tab, newline, ESC, DEL, U+0080..U+009F), at most kMaxLabelBytes.
std::optional<std::string> label_problem(std::string_view label);

}  // namespace rig::db
