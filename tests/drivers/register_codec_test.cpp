// Codec vectors: the expected registers are written out by hand from the values' bit patterns
// (two's complement, IEEE-754), never computed with the code under test.
#include "rig/drivers/register_codec.h"

#include <gtest/gtest.h>

#include <cstdint>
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

TEST(RegisterCodec, ParsesTypeAndOrderNames) {
  EXPECT_EQ(parse_value_type("float64"), ValueType::kFloat64);
  EXPECT_EQ(parse_value_type("float"), std::nullopt);
  EXPECT_EQ(parse_word_order("cdab"), WordOrder::kCdab);
  EXPECT_EQ(parse_word_order("ABCD"), std::nullopt);
  EXPECT_EQ(register_count(ValueType::kFloat64), 4u);
}

}  // namespace
}  // namespace rig::drivers
