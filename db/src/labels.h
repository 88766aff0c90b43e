// Duplicate labels among 10^6, private to db/: a hash table of a million strings was a fifth
// of an import (a node allocation each). Hashes sorted in place cost 16 bytes a label, and the
// import streams its file with only them (the texts of a suspected repeat are read back).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace rig::db {

struct RepeatedLabel {
  std::size_t at = 0;     // the first position, in order, whose label came before
  std::size_t first = 0;  // where that label came first
};

std::optional<RepeatedLabel> first_repeated_label(std::span<const std::string_view> labels);

// A label by its hash and position (and whatever the caller needs of it: the CSV's line).
struct LabelKey {
  uint64_t hash = 0;
  uint32_t at = 0;
  uint32_t line = 0;
};
uint64_t label_hash(std::string_view label);

// Sorts `keys` (by hash, then position) and returns those whose hash some other label shares,
// in position order: the only ones whose text first_repeated_label needs.
std::vector<LabelKey> keys_sharing_a_hash(std::vector<LabelKey>& keys);

// The first repeat among sorted `keys`; same_text(a, b) tells whether the labels at positions a
// and b (both from keys_sharing_a_hash) are equal.
std::optional<RepeatedLabel> first_repeated_label(
    std::span<const LabelKey> sorted, const std::function<bool(uint32_t, uint32_t)>& same_text);

}  // namespace rig::db
