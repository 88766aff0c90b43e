#include "rig/db/label_rule.h"

#include <cstdio>

#include "utf8.h"

namespace rig::db {

std::optional<std::string> label_problem(std::string_view label) {
  if (label.empty()) return "is empty";
  if (!valid_utf8(label)) return "is not valid UTF-8";
  for (std::size_t i = 0; i < label.size(); ++i) {
    const auto c = static_cast<unsigned char>(label[i]);
    unsigned code = c < 0x20 || c == 0x7F ? c : 0x100;
    // U+0080..U+009F are 0xC2 0x80..0x9F in UTF-8 (valid, so the next byte is there).
    if (c == 0xC2 && static_cast<unsigned char>(label[i + 1]) <= 0x9F)
      code = static_cast<unsigned char>(label[i + 1]);
    if (code == 0x100) continue;
    char name[8];
    std::snprintf(name, sizeof name, "U+%04X", code);
    return "has control character " + std::string(name) + " at byte " + std::to_string(i + 1);
  }
  if (label.size() > kMaxLabelBytes)
    return "is " + std::to_string(label.size()) + " bytes long, more than " +
           std::to_string(kMaxLabelBytes);
  return std::nullopt;
}

}  // namespace rig::db
