// libFuzzer: rig profiles and simulator truth files (both through drivers' TOML reader).
#include <cstdint>
#include <string>

#include "rig/drivers/errors.h"
#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/profile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)rig::drivers::parse_profile(text, "fuzz.toml");
  } catch (const rig::drivers::ProfileError&) {
  }
  try {
    (void)rig::drivers::parse_truth(text, "fuzz.toml");
  } catch (const rig::drivers::ProfileError&) {
  }
  return 0;
}
