// The repeated-label check's sort of 10^6 label keys by buckets (db/src/labels.cpp, issue 25)
// orders them as std::sort by hash then position does: with hashes shared, hashes that differ
// only below the buckets' bits, and a bucket holding most of the keys.
#include "labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace rig::db {
namespace {

std::vector<LabelKey> sorted_plainly(std::vector<LabelKey> keys) {
  std::sort(keys.begin(), keys.end(), [](const LabelKey& a, const LabelKey& b) {
    return a.hash != b.hash ? a.hash < b.hash : a.at < b.at;
  });
  return keys;
}

TEST(LabelKeys, SortAsStdSortByHashThenPosition) {
  std::mt19937_64 random(13);
  for (const std::size_t n : {std::size_t{100}, std::size_t{5000}, std::size_t{200000}}) {
    std::vector<LabelKey> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
      const uint64_t r = random();
      // A third random, a third sharing one of few hashes, a third in one top-bits bucket.
      const uint64_t hash = i % 3 == 0 ? r : i % 3 == 1 ? r % 7 : (uint64_t{5} << 58) | (r % 1000);
      keys[i] = {hash, static_cast<uint32_t>(n - i), static_cast<uint32_t>(i)};
    }
    std::shuffle(keys.begin(), keys.end(), random);
    const std::vector<LabelKey> expected = sorted_plainly(keys);
    const std::vector<LabelKey> shared = keys_sharing_a_hash(keys);
    ASSERT_EQ(keys.size(), expected.size());
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(keys[i].hash, expected[i].hash) << n << " at " << i;
      ASSERT_EQ(keys[i].at, expected[i].at) << n << " at " << i;
      ASSERT_EQ(keys[i].line, expected[i].line) << n << " at " << i;
    }
    EXPECT_GT(shared.size(), n / 3);
    EXPECT_TRUE(std::is_sorted(shared.begin(), shared.end(),
                               [](const LabelKey& a, const LabelKey& b) { return a.at < b.at; }));
  }
}

}  // namespace
}  // namespace rig::db
