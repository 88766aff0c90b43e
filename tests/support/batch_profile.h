// A rig profile of several magnetometers (issue 29), made from the shipped default profile's
// text: its [magnetometer] section replaced by `n` [[magnetometer]] entries named slot1..slotN,
// each on a unit id of its own (2, 3, ...), with the default sensor's register map.
#pragma once

#include <stdexcept>
#include <string>

namespace rig::testing {

inline std::string batch_magnetometers_toml(int n) {
  std::string out;
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    out += "[[magnetometer]]\nname = \"slot" + k +
           "\"\nkind = \"modbus\"\nunit_id = " + std::to_string(i + 1) +
           "\nnoise_nT = 1.5\n"
           "[magnetometer.registers]\n"
           "sample_counter = { table = \"input\", address = 100, type = \"uint32\" }\n"
           "x = { table = \"input\", address = 102, type = \"int32\", scale = 0.01 }\n"
           "y = { table = \"input\", address = 104, type = \"int32\", scale = 0.01 }\n"
           "z = { table = \"input\", address = 106, type = \"int32\", scale = 0.01 }\n"
           "temperature = { table = \"input\", address = 108, type = \"int16\", scale = 0.01 }\n\n";
  }
  return out;
}

// `default_text`: drivers/profiles/default.toml as read.
inline std::string batch_profile_text(const std::string& default_text, int n) {
  const auto from = default_text.find("[magnetometer]\n");
  const auto to = default_text.find("[fixture.outputs]");
  if (from == std::string::npos || to == std::string::npos || to < from)
    throw std::runtime_error("the default profile has no [magnetometer] before [fixture.outputs]");
  return default_text.substr(0, from) + batch_magnetometers_toml(n) + default_text.substr(to);
}

}  // namespace rig::testing
