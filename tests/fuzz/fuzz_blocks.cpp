// libFuzzer: the central store's packing of reading blocks (db/src/packed_fields.h). Any
// doubles pack and come back bit for bit; any bytes either unpack to count * stride doubles or
// are refused as a damaged block (rig::db::Error), never read out of bounds.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "packed_fields.h"
#include "rig/db/database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t stride = data[1] % 9 + 1;
  const std::span<const std::byte> rest(reinterpret_cast<const std::byte*>(data) + 2, size - 2);
  if (data[0] & 1) {  // the bytes as doubles: a round trip
    const std::size_t count = rest.size() / 8 / stride;
    const auto f64 = rest.first(8 * count * stride);
    const auto packed = rig::db::blocks::pack_decimal(f64, count, stride);
    const auto back = rig::db::blocks::unpack_decimal(packed, count, stride);
    if (!std::equal(back.begin(), back.end(), f64.begin(), f64.end())) std::abort();
    return 0;
  }
  const std::size_t count = data[0] / 2 + 1;  // the bytes as a packing of 1 to 128 readings
  try {
    const auto back = rig::db::blocks::unpack_decimal(rest, count, stride);
    if (back.size() != 8 * count * stride) std::abort();
  } catch (const rig::db::Error&) {
  }
  return 0;
}
