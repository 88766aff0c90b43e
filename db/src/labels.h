// Duplicate labels among 10^6, private to db/: a hash table of a million strings was a fifth
// of an import (a node allocation each). Hashes sorted in place cost 8 bytes a label.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace rig::db {

struct RepeatedLabel {
  std::size_t at = 0;     // the first position, in order, whose label came before
  std::size_t first = 0;  // where that label came first
};

std::optional<RepeatedLabel> first_repeated_label(std::span<const std::string_view> labels);

}  // namespace rig::db
