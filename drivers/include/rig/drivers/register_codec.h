// Our own codec for values held in 16-bit Modbus registers (libmodbus' float helpers have had
// word-order bugs, so we do not use them).
//
// A value of N bytes is written most significant byte first as A B C D (E F G H for 64 bits).
// The order names how those bytes sit in consecutive registers, register 0 first, each register
// shown high byte first:
//   abcd  big endian:                 [AB][CD]       64-bit: [AB][CD][EF][GH]
//   badc  bytes swapped in each word: [BA][DC]               [BA][DC][FE][HG]
//   cdab  words reversed:             [CD][AB]               [GH][EF][CD][AB]
//   dcba  little endian:              [DC][BA]               [HG][FE][DC][BA]
// A 16-bit value only has a byte order: abcd = cdab = [AB], badc = dcba = [BA].
//
// Engineering value = raw * scale + offset (raw is the integer, or the IEEE-754 number).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace rig::drivers {

enum class ValueType { kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };
enum class WordOrder { kAbcd, kBadc, kCdab, kDcba };

struct RegisterFormat {
  ValueType type = ValueType::kUInt16;
  WordOrder order = WordOrder::kAbcd;
  double scale = 1.0;
  double offset = 0.0;
};

// Number of 16-bit registers a value of this type occupies (1, 2 or 4).
std::size_t register_count(ValueType type) noexcept;

std::optional<ValueType> parse_value_type(std::string_view name) noexcept;
std::optional<WordOrder> parse_word_order(std::string_view name) noexcept;
std::string_view to_string(ValueType type) noexcept;
std::string_view to_string(WordOrder order) noexcept;

// Bit-level layout: `bits` holds the value's register_count*16 low bits.
std::vector<std::uint16_t> pack_bits(std::uint64_t bits, ValueType type, WordOrder order);
std::uint64_t unpack_bits(std::span<const std::uint16_t> words, ValueType type, WordOrder order);

// Registers -> engineering value. words.size() must be register_count(format.type).
double decode(std::span<const std::uint16_t> words, const RegisterFormat& format);

// Engineering value -> registers. Integers are rounded to nearest; a value that does not fit
// the integer type throws std::out_of_range (never silently wraps).
std::vector<std::uint16_t> encode(double value, const RegisterFormat& format);

}  // namespace rig::drivers
