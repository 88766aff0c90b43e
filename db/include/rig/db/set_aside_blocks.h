// Samples taken at a step that are not its reading (schema v13): a block taken again because
// it was unstable or not at rest, or the part of a block that a "stop now" or a fault cut
// short. No fit reads them. They are kept because a reading that was taken is never thrown
// away: a reviewer can see what the rig saw before the retry or the stop.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rig/db/store.h"

namespace rig::db {

struct SetAsideBlock {
  std::string phase;
  std::string label;
  int attempt = 1;     // the step's sampling attempt it was, from 1
  std::string reason;  // why it is not the step's reading, e.g. "std z 3.2 nT > 2.0 nT"
  std::string taken;   // UTC ISO 8601, when it was set aside
};

struct SetAsideRecord {
  int64_t id = 0;
  SetAsideBlock block;
  int64_t samples = 0;
};

// Stores the block and its samples, in one transaction or inside the caller's. A block may be
// empty (a stop before its first sample): it still says the attempt was made.
int64_t add_set_aside_block(Store& store, int64_t session_id, const SetAsideBlock& block,
                            std::span<const Sample> samples);
// In the order they were set aside. NotFound for an unknown session.
std::vector<SetAsideRecord> set_aside_blocks(const Store& store, int64_t session_id);
std::vector<Sample> set_aside_samples(const Store& store, int64_t block_id);

}  // namespace rig::db
