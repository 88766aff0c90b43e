#include "labels.h"

#include <algorithm>
#include <bit>
#include <functional>
#include <utility>

namespace rig::db {
namespace {

// A lambda, not a function: std::sort inlines it (a function pointer was a tenth of an import
// of 10^6 readings).
constexpr auto kHashThenPosition = [](const LabelKey& a, const LabelKey& b) {
  return a.hash != b.hash ? a.hash < b.hash : a.at < b.at;
};

// The order of std::sort with kHashThenPosition, in one pass that scatters the keys into buckets
// by their hash's top bits (std::hash spreads them evenly) and a sort of each small bucket: the
// sort of 10^6 keys was 7 % of an import's samples (issue 25): 99 ms, 40 ms this way.
void sort_by_hash_then_position(std::vector<LabelKey>& keys) {
  constexpr std::size_t kSmall = 1 << 12;
  if (keys.size() < kSmall) return std::sort(keys.begin(), keys.end(), kHashThenPosition);
  const int bits = std::min(20, static_cast<int>(std::bit_width(keys.size())) - 4);  // ~16 a bucket
  const auto bucket = [bits](const LabelKey& k) {
    return static_cast<std::size_t>(k.hash >> (64 - bits));
  };
  std::vector<uint32_t> starts((std::size_t{1} << bits) + 1, 0);
  for (const LabelKey& k : keys) ++starts[bucket(k) + 1];
  for (std::size_t b = 1; b < starts.size(); ++b) starts[b] += starts[b - 1];
  // Into a second vector (16 bytes a reading while it sorts): in place, each key swapped into
  // its bucket (American flag sort), was slower than std::sort; this is 2.5 times faster.
  std::vector<LabelKey> sorted(keys.size());
  std::vector<uint32_t> next(starts.begin(), starts.end() - 1);
  for (const LabelKey& k : keys) sorted[next[bucket(k)]++] = k;
  for (std::size_t b = 0; b + 1 < starts.size(); ++b)
    std::sort(sorted.begin() + starts[b], sorted.begin() + starts[b + 1], kHashThenPosition);
  keys = std::move(sorted);
}

}  // namespace

uint64_t label_hash(std::string_view label) { return std::hash<std::string_view>{}(label); }

std::vector<LabelKey> keys_sharing_a_hash(std::vector<LabelKey>& keys) {
  sort_by_hash_then_position(keys);
  std::vector<LabelKey> shared;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const bool before = i > 0 && keys[i - 1].hash == keys[i].hash;
    const bool after = i + 1 < keys.size() && keys[i + 1].hash == keys[i].hash;
    if (before || after) shared.push_back(keys[i]);
  }
  std::sort(shared.begin(), shared.end(),
            [](const LabelKey& a, const LabelKey& b) { return a.at < b.at; });
  return shared;
}

std::optional<RepeatedLabel> first_repeated_label(
    std::span<const LabelKey> keys, const std::function<bool(uint32_t, uint32_t)>& same_text) {
  std::optional<RepeatedLabel> found;
  // Within a run of equal hashes (a repeat, or rarely a collision), positions ascend: the
  // first earlier position with the same text is where the label came first.
  for (std::size_t run = 0; run < keys.size();) {
    std::size_t end = run + 1;
    while (end < keys.size() && keys[end].hash == keys[run].hash) ++end;
    for (std::size_t j = run + 1; j < end; ++j) {
      const std::size_t at = keys[j].at;
      if (found && at >= found->at) break;  // a later repeat than the one found
      for (std::size_t k = run; k < j; ++k) {
        if (same_text(keys[k].at, keys[j].at)) {
          found = RepeatedLabel{at, keys[k].at};
          break;
        }
      }
      if (found && found->at == at) break;
    }
    run = end;
  }
  return found;
}

std::optional<RepeatedLabel> first_repeated_label(std::span<const std::string_view> labels) {
  std::vector<LabelKey> keys(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    keys[i] = {label_hash(labels[i]), static_cast<uint32_t>(i), 0};
  keys_sharing_a_hash(keys);
  return first_repeated_label(keys, [&](uint32_t a, uint32_t b) { return labels[a] == labels[b]; });
}

}  // namespace rig::db
