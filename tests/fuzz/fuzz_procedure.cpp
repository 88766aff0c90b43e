// libFuzzer: procedure files (TOML through the shape guard, toml++ and the field checks).
#include <cstdint>
#include <string>

#include "rig/procedures/procedure.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)rig::procedures::parse_procedure(text, "fuzz.toml");
  } catch (const rig::procedures::ProcedureError&) {
  }
  return 0;
}
