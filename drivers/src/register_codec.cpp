#include "rig/drivers/register_codec.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rig::drivers {

namespace {

constexpr bool swaps_bytes(WordOrder order) {
  return order == WordOrder::kBadc || order == WordOrder::kDcba;
}
constexpr bool reverses_words(WordOrder order) {
  return order == WordOrder::kCdab || order == WordOrder::kDcba;
}

std::uint16_t byte_swap(std::uint16_t w) { return static_cast<std::uint16_t>((w >> 8) | (w << 8)); }

template <typename Int>
std::uint64_t integer_bits(double raw) {
  const double rounded = std::nearbyint(raw);
  if (!std::isfinite(rounded) || rounded < static_cast<double>(std::numeric_limits<Int>::min()) ||
      rounded > static_cast<double>(std::numeric_limits<Int>::max())) {
    throw std::out_of_range("value " + std::to_string(raw) + " does not fit the register type");
  }
  using Unsigned = std::make_unsigned_t<Int>;
  return static_cast<Unsigned>(static_cast<Int>(rounded));
}

}  // namespace

std::size_t register_count(ValueType type) noexcept {
  switch (type) {
    case ValueType::kInt16:
    case ValueType::kUInt16:
      return 1;
    case ValueType::kInt32:
    case ValueType::kUInt32:
    case ValueType::kFloat32:
      return 2;
    case ValueType::kFloat64:
      return 4;
  }
  return 1;
}

std::optional<ValueType> parse_value_type(std::string_view name) noexcept {
  if (name == "int16") return ValueType::kInt16;
  if (name == "uint16") return ValueType::kUInt16;
  if (name == "int32") return ValueType::kInt32;
  if (name == "uint32") return ValueType::kUInt32;
  if (name == "float32") return ValueType::kFloat32;
  if (name == "float64") return ValueType::kFloat64;
  return std::nullopt;
}

std::optional<WordOrder> parse_word_order(std::string_view name) noexcept {
  if (name == "abcd") return WordOrder::kAbcd;
  if (name == "badc") return WordOrder::kBadc;
  if (name == "cdab") return WordOrder::kCdab;
  if (name == "dcba") return WordOrder::kDcba;
  return std::nullopt;
}

std::string_view to_string(ValueType type) noexcept {
  switch (type) {
    case ValueType::kInt16:
      return "int16";
    case ValueType::kUInt16:
      return "uint16";
    case ValueType::kInt32:
      return "int32";
    case ValueType::kUInt32:
      return "uint32";
    case ValueType::kFloat32:
      return "float32";
    case ValueType::kFloat64:
      return "float64";
  }
  return "?";
}

std::string_view to_string(WordOrder order) noexcept {
  switch (order) {
    case WordOrder::kAbcd:
      return "abcd";
    case WordOrder::kBadc:
      return "badc";
    case WordOrder::kCdab:
      return "cdab";
    case WordOrder::kDcba:
      return "dcba";
  }
  return "?";
}

std::vector<std::uint16_t> pack_bits(std::uint64_t bits, ValueType type, WordOrder order) {
  const std::size_t n = register_count(type);
  std::vector<std::uint16_t> words(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Word i of the big-endian layout holds bits [16*(n-1-i), 16*(n-i)).
    auto w = static_cast<std::uint16_t>(bits >> (16 * (n - 1 - i)));
    if (swaps_bytes(order)) w = byte_swap(w);
    words[reverses_words(order) ? n - 1 - i : i] = w;
  }
  return words;
}

std::uint64_t unpack_bits(std::span<const std::uint16_t> words, ValueType type, WordOrder order) {
  const std::size_t n = register_count(type);
  if (words.size() != n) throw std::invalid_argument("wrong number of registers for the type");
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint16_t w = words[reverses_words(order) ? n - 1 - i : i];
    if (swaps_bytes(order)) w = byte_swap(w);
    bits = (bits << 16) | w;
  }
  return bits;
}

double decode(std::span<const std::uint16_t> words, const RegisterFormat& format) {
  const std::uint64_t bits = unpack_bits(words, format.type, format.order);
  double raw = 0.0;
  switch (format.type) {
    case ValueType::kInt16:
      raw = static_cast<std::int16_t>(bits);
      break;
    case ValueType::kUInt16:
      raw = static_cast<std::uint16_t>(bits);
      break;
    case ValueType::kInt32:
      raw = static_cast<std::int32_t>(bits);
      break;
    case ValueType::kUInt32:
      raw = static_cast<std::uint32_t>(bits);
      break;
    case ValueType::kFloat32:
      raw = std::bit_cast<float>(static_cast<std::uint32_t>(bits));
      break;
    case ValueType::kFloat64:
      raw = std::bit_cast<double>(bits);
      break;
  }
  // Without an offset the value is only scaled: -0.0 + 0.0 would turn a device's -0.0 into
  // +0.0, and a copy of a register should come back bit for bit.
  return format.offset == 0.0 ? raw * format.scale : raw * format.scale + format.offset;
}

std::vector<std::uint16_t> encode(double value, const RegisterFormat& format) {
  assert(format.scale != 0.0);
  const double raw = (value - format.offset) / format.scale;
  std::uint64_t bits = 0;
  switch (format.type) {
    case ValueType::kInt16:
      bits = integer_bits<std::int16_t>(raw);
      break;
    case ValueType::kUInt16:
      bits = integer_bits<std::uint16_t>(raw);
      break;
    case ValueType::kInt32:
      bits = integer_bits<std::int32_t>(raw);
      break;
    case ValueType::kUInt32:
      bits = integer_bits<std::uint32_t>(raw);
      break;
    case ValueType::kFloat32:
      bits = std::bit_cast<std::uint32_t>(static_cast<float>(raw));
      break;
    case ValueType::kFloat64:
      bits = std::bit_cast<std::uint64_t>(raw);
      break;
  }
  return pack_bits(bits, format.type, format.order);
}

}  // namespace rig::drivers
