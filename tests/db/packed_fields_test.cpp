// The central store's packing of a block's doubles (encoding 'decimal', schema v9): every
// double back bit for bit, whatever it is, and fewer bytes for the decimal values of an import.
#include "packed_fields.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "reading_blocks.h"
#include "rig/db/database.h"

namespace rig::db::blocks {
namespace {

std::vector<std::byte> f64_of(const std::vector<double>& values) {
  std::vector<std::byte> out(8 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    uint64_t bits = std::bit_cast<uint64_t>(values[i]);
    for (int b = 0; b < 8; ++b, bits >>= 8) out[8 * i + b] = static_cast<std::byte>(bits & 0xff);
  }
  return out;
}

// What strtod makes of the value printed with `decimals` digits: a CSV's number.
double decimal(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return std::strtod(text, nullptr);
}

// count readings of 9 columns as an import has them: angles to 0.0001 degree, fields to 0.001 nT.
std::vector<double> imported_columns(std::size_t count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-180, 180), field(-60000, 60000);
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i)
    for (int k = 0; k < 9; ++k)
      values.push_back(k < 3 ? decimal(angle(rng), 4) : decimal(field(rng), 3));
  return values;
}

// Each column's first byte, found by walking the packing as packed_fields.h describes it.
std::vector<int> scales_of(const std::vector<std::byte>& packed, std::size_t count,
                           std::size_t stride) {
  std::vector<int> scales;
  std::size_t at = 0;
  for (std::size_t c = 0; c < stride; ++c) {
    const int scale = std::to_integer<int>(packed.at(at));
    scales.push_back(scale);
    at += scale == 255 ? 1 + 8 * count
                       : 10 + (count * std::to_integer<std::size_t>(packed.at(at + 1)) + 7) / 8;
  }
  EXPECT_EQ(at, packed.size());
  return scales;
}

void expect_round_trip(const std::vector<double>& values, std::size_t stride) {
  const auto f64 = f64_of(values);
  const std::size_t count = values.size() / stride;
  const auto packed = pack_decimal(f64, count, stride);
  EXPECT_EQ(unpack_decimal(packed, count, stride), f64);  // bytes: -0.0 and NaN's bits too
}

TEST(PackedFields, DecimalReadingsComeBackBitForBitInFewerThanHalfTheBytes) {
  for (const std::size_t count : {1u, 2u, 7u, 1023u, 1024u}) {
    const auto values = imported_columns(count, 3 + static_cast<unsigned>(count));
    expect_round_trip(values, 9);
    const auto packed = pack_decimal(f64_of(values), count, 9);
    if (count == 1024) {
      // Independently: 22 bits for 3.6e6 ten-thousandths of a degree, 27 for 1.2e8
      // thousandths of a nT, and 10 bytes of header a column.
      const std::size_t expected = 3 * (10 + (1024 * 22 + 7) / 8) + 6 * (10 + (1024 * 27 + 7) / 8);
      EXPECT_EQ(packed.size(), expected);
      EXPECT_LT(packed.size(), 72u * 1024 / 2);
    }
  }
}

TEST(PackedFields, ValuesOfNoShortDecimalFormComeBackExactAndNoLarger) {
  // 53-bit mantissas: each is q / 10^12 for some q (the decimals are closer than a double's
  // spacing there), but that q takes about 57 bits, and then raw is no larger.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> any(-1e5, 1e5);
  std::vector<double> full;
  for (int i = 0; i < 9 * 300; ++i) full.push_back(any(rng));
  expect_round_trip(full, 9);
  EXPECT_LE(pack_decimal(f64_of(full), 300, 9).size(), 9 * (1 + 300 * 8u));
  expect_round_trip(std::vector<double>(full.begin(), full.begin() + 9), 9);  // one reading
  EXPECT_EQ(scales_of(pack_decimal(f64_of(imported_columns(1, 1)), 1, 9), 1, 9),
            std::vector<int>(9, 255));  // one reading: a header costs more than it saves

  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const double odd : {-0.0, inf, -inf, nan, tiny, 1e300, -1e-300, 0.1 + 0.2}) {
    std::vector<double> values = imported_columns(50, 2);
    values[9 * 17 + 4] = odd;  // one value in column 4 of reading 17
    expect_round_trip(values, 9);
    EXPECT_EQ(scales_of(pack_decimal(f64_of(values), 50, 9), 50, 9),
              (std::vector<int>{4, 4, 4, 3, 255, 3, 3, 3, 3}))
        << odd;
  }
}

TEST(PackedFields, EqualColumnsNeedNoBitsAndWideOnesUpTo63) {
  std::vector<double> values;
  for (int i = 0; i < 100; ++i) {
    const double n = i;
    values.push_back(46000.5);                         // one value: width 0
    values.push_back(i % 2 ? -5.0e18 : 5.0e18);        // integers beyond 2^62: raw
    values.push_back(i % 2 ? -4.0e18 : 4.0e18 + 512);  // 8e18 wide: 63 bits
    values.push_back(n / 1e18);                        // scale 18
    values.push_back(n * 1e-19 + 0.5e-19);             // beyond scale 18: raw
    values.push_back(static_cast<double>(-i));         // integers to -99 (0 as +0.0), scale 0
    values.push_back(0);
  }
  expect_round_trip(values, 7);
  const auto packed = pack_decimal(f64_of(values), 100, 7);
  EXPECT_EQ(scales_of(packed, 100, 7), (std::vector<int>{1, 255, 0, 18, 255, 0, 0}));
  EXPECT_EQ(std::to_integer<int>(packed[1]), 0);  // 46000.5 a hundred times: no bits
}

TEST(PackedFields, EveryWidthPacksAndUnpacks) {
  std::mt19937_64 rng(5);
  // Integer doubles of up to 63 bits' span (beyond 2^53 every double is an integer).
  for (int width = 1; width <= 63; ++width) {
    for (const std::size_t count : {1u, 3u, 64u, 65u, 333u}) {
      std::vector<double> values;
      for (std::size_t i = 0; i < count; ++i) {
        const auto q = static_cast<int64_t>(rng() >> (64 - width));
        values.push_back(static_cast<double>(q - (int64_t{1} << (width - 1))));
      }
      const auto f64 = f64_of(values);
      const auto packed = pack_decimal(f64, count, 1);
      ASSERT_EQ(unpack_decimal(packed, count, 1), f64) << "width " << width << " count " << count;
    }
  }
}

TEST(PackedFields, DamagedBytesAreRefusedNotMisread) {
  const auto values = imported_columns(40, 9);
  auto packed = pack_decimal(f64_of(values), 40, 9);
  const auto refused = [](std::vector<std::byte> bytes, std::size_t count) {
    try {
      unpack_decimal(bytes, count, 9);
    } catch (const Error& e) {
      return e.code() == 11;  // SQLITE_CORRUPT
    }
    return false;
  };
  EXPECT_TRUE(refused({packed.begin(), packed.end() - 1}, 40));  // a byte short
  auto longer = packed;
  longer.push_back(std::byte{0});
  EXPECT_TRUE(refused(longer, 40));
  EXPECT_TRUE(refused(packed, 41));  // another count
  auto bad_scale = packed;
  bad_scale[0] = std::byte{19};
  EXPECT_TRUE(refused(bad_scale, 40));
  auto bad_width = packed;
  bad_width[1] = std::byte{64};
  EXPECT_TRUE(refused(bad_width, 40));
  EXPECT_TRUE(refused({}, 40));
  EXPECT_THROW(pack_decimal(f64_of(values), 41, 9), std::invalid_argument);
}

// The block decoder reads both encodings to the same readings.
TEST(PackedFields, ABlockDecodesTheSameFromEitherEncoding) {
  std::vector<solver::ReadingPair> pairs;
  const auto values = imported_columns(30, 4);
  for (std::size_t i = 0; i < 30; ++i) {
    const double* v = values.data() + 9 * i;
    pairs.push_back(solver::make_vector_pair("r" + std::to_string(i), solver::ReadingSet::kFit,
                                             {v[0], v[1], v[2]}, {v[3], v[4], v[5]},
                                             {v[6], v[7], v[8]}));
  }
  const EncodedBlock block = encode(pairs, Reference::kVector);
  const auto packed = pack_decimal(block.fields, block.count, 9);
  std::vector<solver::ReadingPair> plain, unpacked;
  decode({"f64", "vector", block.count, block.labels, block.sets, block.fields}, &plain);
  decode({"decimal", "vector", block.count, block.labels, block.sets, packed}, &unpacked);
  ASSERT_EQ(plain.size(), 30u);
  ASSERT_EQ(unpacked.size(), 30u);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(unpacked[i].label, plain[i].label);
    EXPECT_EQ(unpacked[i].attitude, plain[i].attitude);
    EXPECT_EQ(*unpacked[i].reference_nT, *plain[i].reference_nT);
    EXPECT_EQ(unpacked[i].measured_nT, plain[i].measured_nT);
  }
  EXPECT_THROW(decode({"zstd", "vector", block.count, block.labels, block.sets, packed}, &plain),
               Error);
}

}  // namespace
}  // namespace rig::db::blocks
