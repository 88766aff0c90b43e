// libFuzzer: the reading CSV parser never crashes, and what it accepts is within its limits.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rig/db/csv_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto parsed = rig::db::parse_reading_csv_bytes(bytes, "fuzz.csv");
    for (const auto& pair : parsed.pairs) {
      if (!pair.measured_nT.allFinite() || std::abs(pair.measured_nT.x()) > 1e7) std::abort();
      if (pair.label.empty()) std::abort();
    }
  } catch (const rig::db::InputError&) {
  }
  return 0;
}
