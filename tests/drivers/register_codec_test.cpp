// Codec vectors: the expected registers are written out by hand from the values' bit patterns
// (two's complement, IEEE-754), never computed with the code under test.
#include "rig/drivers/register_codec.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rig::drivers {
namespace {

using Words = std::vector<std::uint16_t>;

struct Vector {
  ValueType type;
  double value;
  Words abcd, badc, cdab, dcba;
};

// clang-format off
const Vector kVectors[] = {
  // -2 = 0xFFFE
  {ValueType::kInt16, -2.0, {0xFFFE}, {0xFEFF}, {0xFFFE}, {0xFEFF}},
  // 4660 = 0x1234
  {ValueType::kUInt16, 4660.0, {0x1234}, {0x3412}, {0x1234}, {0x3412}},
  // 65535 = 0xFFFF (top of the range)
  {ValueType::kUInt16, 65535.0, {0xFFFF}, {0xFFFF}, {0xFFFF}, {0xFFFF}},
  // -123456789 = 0xF8A432EB
  {ValueType::kInt32, -123456789.0, {0xF8A4, 0x32EB}, {0xA4F8, 0xEB32}, {0x32EB, 0xF8A4},
   {0xEB32, 0xA4F8}},
  // 305419896 = 0x12345678
  {ValueType::kUInt32, 305419896.0, {0x1234, 0x5678}, {0x3412, 0x7856}, {0x5678, 0x1234},
   {0x7856, 0x3412}},
  // 1.0f = 0x3F800000
  {ValueType::kFloat32, 1.0, {0x3F80, 0x0000}, {0x803F, 0x0000}, {0x0000, 0x3F80},
   {0x0000, 0x803F}},
  // -2.5f = 0xC0200000
  {ValueType::kFloat32, -2.5, {0xC020, 0x0000}, {0x20C0, 0x0000}, {0x0000, 0xC020},
   {0x0000, 0x20C0}},
  // 0.15625f = 0x3E200000
  {ValueType::kFloat32, 0.15625, {0x3E20, 0x0000}, {0x203E, 0x0000}, {0x0000, 0x3E20},
   {0x0000, 0x203E}},
  // pi = 0x400921FB54442D18
  {ValueType::kFloat64, 3.141592653589793, {0x4009, 0x21FB, 0x5444, 0x2D18},
   {0x0940, 0xFB21, 0x4454, 0x182D}, {0x2D18, 0x5444, 0x21FB, 0x4009},
   {0x182D, 0x4454, 0xFB21, 0x0940}},
  // 1.0 = 0x3FF0000000000000
  {ValueType::kFloat64, 1.0, {0x3FF0, 0, 0, 0}, {0xF03F, 0, 0, 0}, {0, 0, 0, 0x3FF0},
   {0, 0, 0, 0xF03F}},
};
// clang-format on

TEST(RegisterCodec, EncodesAndDecodesEveryTypeInEveryOrder) {
  for (const Vector& v : kVectors) {
    const std::pair<WordOrder, const Words*> orders[] = {{WordOrder::kAbcd, &v.abcd},
                                                         {WordOrder::kBadc, &v.badc},
                                                         {WordOrder::kCdab, &v.cdab},
                                                         {WordOrder::kDcba, &v.dcba}};
    for (const auto& [order, words] : orders) {
      SCOPED_TRACE(std::string(to_string(v.type)) + " " + std::string(to_string(order)) + " " +
                   std::to_string(v.value));
      const RegisterFormat format{v.type, order, 1.0, 0.0};
      EXPECT_EQ(encode(v.value, format), *words);
      EXPECT_EQ(decode(*words, format), v.value);
    }
  }
}

TEST(RegisterCodec, PacksSixtyFourBitPatternsByteByByte) {
  const std::uint64_t bits = 0x0123456789ABCDEFull;
  EXPECT_EQ(pack_bits(bits, ValueType::kFloat64, WordOrder::kAbcd),
            (Words{0x0123, 0x4567, 0x89AB, 0xCDEF}));
  EXPECT_EQ(pack_bits(bits, ValueType::kFloat64, WordOrder::kBadc),
            (Words{0x2301, 0x6745, 0xAB89, 0xEFCD}));
  EXPECT_EQ(pack_bits(bits, ValueType::kFloat64, WordOrder::kCdab),
            (Words{0xCDEF, 0x89AB, 0x4567, 0x0123}));
  EXPECT_EQ(pack_bits(bits, ValueType::kFloat64, WordOrder::kDcba),
            (Words{0xEFCD, 0xAB89, 0x6745, 0x2301}));
  for (auto order : {WordOrder::kAbcd, WordOrder::kBadc, WordOrder::kCdab, WordOrder::kDcba}) {
    EXPECT_EQ(unpack_bits(pack_bits(bits, ValueType::kFloat64, order), ValueType::kFloat64, order),
              bits);
  }
}

TEST(RegisterCodec, AppliesScaleAndOffset) {
  // 4 670 000 = 0x00474230 counts of 0.01 nT = 46 700 nT.
  const RegisterFormat field{ValueType::kInt32, WordOrder::kAbcd, 0.01, 0.0};
  EXPECT_EQ(encode(46700.0, field), (Words{0x0047, 0x4230}));
  EXPECT_DOUBLE_EQ(decode(Words{0x0047, 0x4230}, field), 46700.0);
  // raw 1000 = 0x03E8, * 0.1 - 50 = 50.
  const RegisterFormat temp{ValueType::kUInt16, WordOrder::kAbcd, 0.1, -50.0};
  EXPECT_EQ(encode(50.0, temp), (Words{0x03E8}));
  EXPECT_DOUBLE_EQ(decode(Words{0x03E8}, temp), 50.0);
  // Negative scaled: -1.5 nT at 0.01 = -150 = 0xFF6A as int16.
  const RegisterFormat small{ValueType::kInt16, WordOrder::kBadc, 0.01, 0.0};
  EXPECT_EQ(encode(-1.5, small), (Words{0x6AFF}));
  EXPECT_DOUBLE_EQ(decode(Words{0x6AFF}, small), -1.5);
}

TEST(RegisterCodec, RefusesIntegersThatDoNotFit) {
  EXPECT_THROW(encode(40000.0, {ValueType::kInt16}), std::out_of_range);
  EXPECT_THROW(encode(-1.0, {ValueType::kUInt16}), std::out_of_range);
  EXPECT_THROW(encode(4294967296.0, {ValueType::kUInt32}), std::out_of_range);
  EXPECT_THROW(encode(1e6, {ValueType::kInt16, WordOrder::kAbcd, 0.01, 0.0}), std::out_of_range);
  EXPECT_NO_THROW(encode(-32768.0, {ValueType::kInt16}));
}

// An independent packer: the value's bytes as the machine holds them (memcpy), put in big-endian
// order A B C D ..., then laid into registers by moving bytes (never words, as the codec does):
// abcd [A B][C D], badc [B A][D C], cdab the words of abcd reversed, dcba every byte reversed.
template <typename T>
Words packed_by_bytes(T value, WordOrder order) {
  constexpr std::size_t n = sizeof(T);
  std::uint8_t native[n];
  std::memcpy(native, &value, n);
  std::uint8_t be[n];
  for (std::size_t i = 0; i < n; ++i) {
    be[i] = std::endian::native == std::endian::little ? native[n - 1 - i] : native[i];
  }
  Words words(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    std::uint8_t hi = 0, lo = 0;
    switch (order) {
      case WordOrder::kAbcd:
        hi = be[2 * k];
        lo = be[2 * k + 1];
        break;
      case WordOrder::kBadc:
        hi = be[2 * k + 1];
        lo = be[2 * k];
        break;
      case WordOrder::kCdab:
        hi = be[n - 2 - 2 * k];
        lo = be[n - 1 - 2 * k];
        break;
      case WordOrder::kDcba:
        hi = be[n - 1 - 2 * k];
        lo = be[n - 2 - 2 * k];
        break;
    }
    words[k] = static_cast<std::uint16_t>(hi << 8 | lo);
  }
  return words;
}

constexpr WordOrder kOrders[] = {WordOrder::kAbcd, WordOrder::kBadc, WordOrder::kCdab,
                                 WordOrder::kDcba};

template <typename T>
void expect_both_directions(ValueType type, std::initializer_list<T> values) {
  for (const T value : values) {
    for (const WordOrder order : kOrders) {
      SCOPED_TRACE(std::string(to_string(type)) + " " + std::string(to_string(order)) + " " +
                   std::to_string(value));
      const RegisterFormat format{type, order, 1.0, 0.0};
      const Words bytes = packed_by_bytes(value, order);
      EXPECT_EQ(encode(static_cast<double>(value), format), bytes);
      const double back = decode(bytes, format);
      // Bit for bit: -0.0 keeps its sign, a subnormal its last bit.
      EXPECT_EQ(std::bit_cast<std::uint64_t>(back),
                std::bit_cast<std::uint64_t>(static_cast<double>(value)));
    }
  }
}

TEST(RegisterCodec, Float64InEveryOrderMatchesIndependentlyPackedBytes) {
  expect_both_directions<double>(
      ValueType::kFloat64,
      {0.0, -0.0, 1.0, -46700.123456789, 35504.000000001, 4.9e-324 /* smallest subnormal */,
       2.2250738585072014e-308, std::numeric_limits<double>::max(),
       -std::numeric_limits<double>::infinity()});
}

TEST(RegisterCodec, Float32AndIntegersInEveryOrderMatchIndependentlyPackedBytes) {
  expect_both_directions<float>(ValueType::kFloat32, {0.0f, -0.0f, 46.7f, -1.0e-40f, 3.0e38f});
  expect_both_directions<std::int32_t>(
      ValueType::kInt32, {0, -1, 325780, -90000, std::numeric_limits<std::int32_t>::min(),
                          std::numeric_limits<std::int32_t>::max()});
  expect_both_directions<std::int16_t>(ValueType::kInt16, {0, -1, -32768, 32767, 12345});
  expect_both_directions<std::uint16_t>(ValueType::kUInt16, {0, 1, 65535, 0xABCD});
}

// A uint32 sample counter runs to 2^32 - 1 and wraps to 0: both ends in every order, and the
// value past the top is refused rather than silently wrapped by the codec (the counter's owner
// wraps it).
TEST(RegisterCodec, Uint32CounterBothEndsInEveryOrderAndNoSilentWrap) {
  expect_both_directions<std::uint32_t>(ValueType::kUInt32,
                                        {0u, 1u, 0x12345678u, 0xFFFFFFFEu, 0xFFFFFFFFu});
  for (const WordOrder order : kOrders) {
    EXPECT_EQ(encode(4294967295.0, {ValueType::kUInt32, order}), (Words{0xFFFF, 0xFFFF}));
    EXPECT_THROW(encode(4294967296.0, {ValueType::kUInt32, order}), std::out_of_range);
    // Decoded unsigned: the top is 4294967295, never -1.
    EXPECT_EQ(decode(Words{0xFFFF, 0xFFFF}, {ValueType::kUInt32, order}), 4294967295.0);
  }
}

TEST(RegisterCodec, ParsesTypeAndOrderNames) {
  EXPECT_EQ(parse_value_type("float64"), ValueType::kFloat64);
  EXPECT_EQ(parse_value_type("float"), std::nullopt);
  EXPECT_EQ(parse_word_order("cdab"), WordOrder::kCdab);
  EXPECT_EQ(parse_word_order("ABCD"), std::nullopt);
  EXPECT_EQ(register_count(ValueType::kFloat64), 4u);
}

}  // namespace
}  // namespace rig::drivers
