// A rig profile of several magnetometers (issue 29), made from the shipped default profile's
// text: its [magnetometer] section replaced by `n` [[magnetometer]] entries named slot1..slotN,
// each on a unit id of its own (2, 3, ...), with the default sensor's register map.
#pragma once

#include <stdexcept>
#include <string>

namespace rig::testing {

// One [[magnetometer]] entry: the default sensor's register map moved to `base` (counter at
// base, x, y, z at base + 2, 4, 6, temperature at base + 8: 9 registers).
inline std::string slot_toml(int k, int unit_id, int base) {
  const auto at = [base](int offset) { return std::to_string(base + offset); };
  return "[[magnetometer]]\nname = \"slot" + std::to_string(k) +
         "\"\nkind = \"modbus\"\nunit_id = " + std::to_string(unit_id) +
         "\nnoise_nT = 1.5\n"
         "[magnetometer.registers]\n"
         "sample_counter = { table = \"input\", address = " +
         at(0) +
         ", type = \"uint32\" }\n"
         "x = { table = \"input\", address = " +
         at(2) +
         ", type = \"int32\", scale = 0.01 }\n"
         "y = { table = \"input\", address = " +
         at(4) +
         ", type = \"int32\", scale = 0.01 }\n"
         "z = { table = \"input\", address = " +
         at(6) +
         ", type = \"int32\", scale = 0.01 }\n"
         "temperature = { table = \"input\", address = " +
         at(8) + ", type = \"int16\", scale = 0.01 }\n\n";
}

inline std::string batch_magnetometers_toml(int n) {
  std::string out;
  for (int i = 1; i <= n; ++i) out += slot_toml(i, i + 1, 100);
  return out;
}

// `n` slots behind one multiplexer board: all on unit id 2, slot k's registers at
// 200 + stride * (k - 1). A stride of 9 makes them contiguous.
inline std::string multiplexer_magnetometers_toml(int n, int stride) {
  std::string out;
  for (int i = 1; i <= n; ++i) out += slot_toml(i, 2, 200 + stride * (i - 1));
  return out;
}

// `default_text`: drivers/profiles/default.toml as read; its [magnetometer] (and the chamber
// after it) replaced by `magnetometers`.
inline std::string with_magnetometers(const std::string& default_text,
                                      const std::string& magnetometers) {
  const auto from = default_text.find("[magnetometer]\n");
  const auto to = default_text.find("[fixture.outputs]");
  if (from == std::string::npos || to == std::string::npos || to < from)
    throw std::runtime_error("the default profile has no [magnetometer] before [fixture.outputs]");
  return default_text.substr(0, from) + magnetometers + default_text.substr(to);
}

inline std::string batch_profile_text(const std::string& default_text, int n) {
  return with_magnetometers(default_text, batch_magnetometers_toml(n));
}

}  // namespace rig::testing
