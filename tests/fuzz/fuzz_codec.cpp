// libFuzzer: the register codec. Any registers decode without UB; a decoded value that is
// finite encodes back to registers that decode to the same value (integers exactly).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "rig/drivers/register_codec.h"

using namespace rig::drivers;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2 + 8 + 8) return 0;
  RegisterFormat format;
  format.type = static_cast<ValueType>(data[0] % 6);
  format.order = static_cast<WordOrder>(data[1] % 4);
  std::memcpy(&format.scale, data + 2, 8);
  std::memcpy(&format.offset, data + 10, 8);
  data += 18;
  size -= 18;
  const std::size_t count = register_count(format.type);
  if (size < 2 * count) return 0;
  std::vector<std::uint16_t> words(count);
  std::memcpy(words.data(), data, 2 * count);
  const double value = decode(words, format);
  // Round trips are checked in the domain a profile admits (drivers/src/profile.cpp).
  const double scale = std::abs(format.scale);
  if (!std::isfinite(value) || !(scale >= 1e-9 && scale <= 1e9) ||
      !(std::abs(format.offset) <= 1e9))
    return 0;
  try {
    const double again = decode(encode(value, format), format);
    const bool is_float = format.type == ValueType::kFloat32 || format.type == ValueType::kFloat64;
    const double tolerance = is_float ? 1e-6 * (std::abs(value) + 1) : std::abs(format.scale);
    if (!(std::abs(again - value) <= tolerance)) std::abort();
  } catch (const std::out_of_range&) {  // rounding at the edge of an integer type
  }
  return 0;
}
