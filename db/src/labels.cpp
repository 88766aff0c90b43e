#include "labels.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace rig::db {

std::optional<RepeatedLabel> first_repeated_label(std::span<const std::string_view> labels) {
  std::vector<std::pair<uint64_t, std::size_t>> keys(labels.size());  // (hash, position)
  for (std::size_t i = 0; i < labels.size(); ++i)
    keys[i] = {std::hash<std::string_view>{}(labels[i]), i};
  std::sort(keys.begin(), keys.end());
  std::optional<RepeatedLabel> found;
  // Within a run of equal hashes (a repeat, or rarely a collision), positions ascend: the
  // first earlier position with the same text is where the label came first.
  for (std::size_t run = 0; run < keys.size();) {
    std::size_t end = run + 1;
    while (end < keys.size() && keys[end].first == keys[run].first) ++end;
    for (std::size_t j = run + 1; j < end; ++j) {
      const std::size_t at = keys[j].second;
      if (found && at >= found->at) break;  // a later repeat than the one found
      for (std::size_t k = run; k < j; ++k) {
        if (labels[keys[k].second] == labels[at]) {
          found = RepeatedLabel{at, keys[k].second};
          break;
        }
      }
      if (found && found->at == at) break;
    }
    run = end;
  }
  return found;
}

}  // namespace rig::db
