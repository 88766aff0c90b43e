#include "common/json_text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

namespace rig::app::internal {

void append_json_number(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "\"NaN\"";
  } else if (std::isinf(value)) {
    out += value > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  } else {
    // The function nlohmann's serializer formats a double with (Grisu2, "1.0" for integral
    // values, exponents past 1e15 and below 1e-4 as "1e+21", "1e-05"), so the bytes are its
    // by construction. Not std::to_chars: its digits are the shortest, and Grisu2's are not
    // always (about 1 double in 700: 1e23 dumps as 9.999999999999999e+22).
    std::array<char, 64> digits;  // as its serializer's buffer
    const char* end =
        nlohmann::detail::to_chars(digits.data(), digits.data() + digits.size(), value);
    out.append(digits.data(), static_cast<std::size_t>(end - digits.data()));
  }
}

void append_json_string(std::string& out, std::string_view text) {
  const bool plain = std::all_of(text.begin(), text.end(), [](char c) {
    return c >= 0x20 && c < 0x7F && c != '"' && c != '\\';
  });
  if (!plain) {  // escapes, controls, UTF-8 and its checks: nlohmann's own
    out += nlohmann::json(std::string(text)).dump();
    return;
  }
  out += '"';
  out += text;
  out += '"';
}

}  // namespace rig::app::internal
