#include "packed_fields.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "rig/db/database.h"

namespace rig::db::blocks {
namespace {

constexpr int kMaxScale = 18;
constexpr uint8_t kRaw = 255;
constexpr std::size_t kHeader = 10;  // scale, width, base

// 10^e, exact in a double up to 10^22.
constexpr std::array<double, kMaxScale + 1> kPow10 = [] {
  std::array<double, kMaxScale + 1> p{};
  double v = 1;
  for (double& x : p) {
    x = v;
    v *= 10;
  }
  return p;
}();

uint64_t load_u64(const std::byte* in, std::size_t n = 8) {
  uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) | std::to_integer<uint64_t>(in[i]);
  return v;
}

void store_u64(uint64_t v, std::byte* out, std::size_t n = 8) {
  for (std::size_t i = 0; i < n; ++i, v >>= 8) out[i] = static_cast<std::byte>(v & 0xff);
}

double value_at(std::span<const std::byte> f64, std::size_t index) {
  return std::bit_cast<double>(load_u64(f64.data() + 8 * index));
}

// q with (double) q / 10^e == v to the bit, if there is one within int64's safe range.
bool exact_at(double v, int e, int64_t* q) {
  const double scaled = v * kPow10[e];
  if (!(std::fabs(scaled) < 0x1p62)) return false;  // also NaN and infinities
  const int64_t rounded = std::llround(scaled);
  if (std::bit_cast<uint64_t>(static_cast<double>(rounded) / kPow10[e]) !=
      std::bit_cast<uint64_t>(v))
    return false;
  *q = rounded;
  return true;
}

// The column's q at one scale, the least that fits its every value; false: none does.
bool column_integers(std::span<const std::byte> f64, std::size_t count, std::size_t stride,
                     std::size_t column, std::vector<int64_t>* q, int* scale) {
  int e = 0;
  int64_t ignored = 0;
  for (std::size_t i = 0; i < count; ++i) {  // a value exact at e is at e + 1 (within range)
    const double v = value_at(f64, i * stride + column);
    while (e <= kMaxScale && !exact_at(v, e, &ignored)) ++e;
    if (e > kMaxScale) return false;
  }
  q->resize(count);
  for (std::size_t i = 0; i < count; ++i)  // and each again at the column's scale
    if (!exact_at(value_at(f64, i * stride + column), e, &(*q)[i])) return false;
  *scale = e;
  return true;
}

void put_bits(const std::vector<int64_t>& q, int64_t base, int width, std::byte* out) {
  uint64_t held = 0;
  int n = 0;  // bits in `held`, always < 64
  for (const int64_t v : q) {
    const uint64_t x = static_cast<uint64_t>(v) - static_cast<uint64_t>(base);
    held |= x << n;
    if (n + width < 64) {
      n += width;
      continue;
    }
    store_u64(held, out);
    out += 8;
    const int used = 64 - n;  // of x's bits, in the word just written
    held = used == 64 ? 0 : x >> used;
    n = n + width - 64;
  }
  store_u64(held, out, static_cast<std::size_t>((n + 7) / 8));
}

[[noreturn]] void corrupt_packing(const std::string& what) {
  throw Error(
      "a packed block of imported readings " + what + " (a damaged or hand-edited central store?)",
      SQLITE_CORRUPT);
}

std::size_t packed_bytes(std::size_t count, int width) {
  return (count * static_cast<std::size_t>(width) + 7) / 8;
}

}  // namespace

std::vector<std::byte> pack_decimal(std::span<const std::byte> f64, std::size_t count,
                                    std::size_t stride) {
  if (f64.size() != 8 * count * stride)
    throw std::invalid_argument("pack_decimal: " + std::to_string(f64.size()) + " bytes are not " +
                                std::to_string(count * stride) + " doubles");
  std::vector<std::byte> out;
  out.reserve(f64.size());
  std::vector<int64_t> q;
  for (std::size_t column = 0; column < stride; ++column) {
    int scale = 0, width = 64;
    int64_t base = 0, top = 0;
    if (column_integers(f64, count, stride, column, &q, &scale)) {
      for (std::size_t i = 0; i < count; ++i) {
        base = i ? std::min(base, q[i]) : q[i];
        top = i ? std::max(top, q[i]) : q[i];
      }
      width = std::bit_width(static_cast<uint64_t>(top) - static_cast<uint64_t>(base));
    }
    // Raw where no scale fits, and where packing would save nothing (a wide column, or a few
    // readings: the header is 10 bytes).
    if (width == 64 || kHeader + packed_bytes(count, width) >= 1 + 8 * count) {
      out.push_back(static_cast<std::byte>(kRaw));
      for (std::size_t i = 0; i < count; ++i) {
        const std::byte* v = f64.data() + 8 * (i * stride + column);
        out.insert(out.end(), v, v + 8);
      }
      continue;
    }
    const std::size_t at = out.size();
    out.resize(at + kHeader + packed_bytes(count, width));
    out[at] = static_cast<std::byte>(scale);
    out[at + 1] = static_cast<std::byte>(width);
    store_u64(static_cast<uint64_t>(base), out.data() + at + 2);
    if (width > 0) put_bits(q, base, width, out.data() + at + kHeader);
  }
  return out;
}

std::vector<std::byte> unpack_decimal(std::span<const std::byte> packed, std::size_t count,
                                      std::size_t stride) {
  std::vector<std::byte> f64(8 * count * stride);
  std::size_t at = 0;
  const auto need = [&](std::size_t bytes, std::size_t column) {
    if (packed.size() - at < bytes)
      corrupt_packing("ends inside column " + std::to_string(column + 1) + " of " +
                      std::to_string(stride));
  };
  for (std::size_t column = 0; column < stride; ++column) {
    need(1, column);
    const auto scale = std::to_integer<uint8_t>(packed[at]);
    if (scale == kRaw) {
      ++at;
      need(8 * count, column);
      for (std::size_t i = 0; i < count; ++i, at += 8)
        std::copy_n(packed.data() + at, 8, f64.data() + 8 * (i * stride + column));
      continue;
    }
    need(kHeader, column);
    const auto width = std::to_integer<uint8_t>(packed[at + 1]);
    if (scale > kMaxScale || width > 63)
      corrupt_packing("has the scale " + std::to_string(scale) + " and width " +
                      std::to_string(width));
    const auto base = static_cast<uint64_t>(load_u64(packed.data() + at + 2));
    at += kHeader;
    const std::size_t bytes = packed_bytes(count, width);
    need(bytes, column);
    const uint64_t mask = width == 0 ? 0 : (uint64_t{1} << width) - 1;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t bit = i * width, first = bit / 8;
      // Up to 63 bits from any bit offset: 9 bytes at most, read as two words.
      const std::size_t n = std::min<std::size_t>(8, bytes - std::min(bytes, first));
      uint64_t x = n ? load_u64(packed.data() + at + first, n) >> (bit % 8) : 0;
      if (bit % 8 + width > 64) x |= load_u64(packed.data() + at + first + 8, 1) << (64 - bit % 8);
      const auto q = static_cast<int64_t>(base + (x & mask));
      const double v = static_cast<double>(q) / kPow10[scale];
      store_u64(std::bit_cast<uint64_t>(v), f64.data() + 8 * (i * stride + column));
    }
    at += bytes;
  }
  if (at != packed.size())
    corrupt_packing("has " + std::to_string(packed.size() - at) + " bytes beyond its " +
                    std::to_string(count) + " readings");
  return f64;
}

}  // namespace rig::db::blocks
