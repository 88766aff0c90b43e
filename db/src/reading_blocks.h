// The compact layout of imported readings (schema v6), private to db/: a row of
// reading_blocks holds up to kReadingsPerBlock readings of one session, in file order.
//
//   labels  TEXT  the labels, joined by '\n' (a CSV label cannot hold a newline)
//   sets    TEXT  one character a reading: 'f' (fit set) or 't' (test set)
//   fields  BLOB  per reading, little-endian IEEE-754 doubles: phi, gamma, theta (degrees),
//                 then the reference, ref_x, ref_y, ref_z ('vector' blocks) or ref_total
//                 ('total' blocks), then meas_x, meas_y, meas_z (nT): 9 or 7 doubles
//
// The doubles are the parsed values themselves, so the layout is lossless: the same numbers
// a step row's REAL columns held before. That layout is the block's encoding 'f64', the only
// one a rig's file holds; the central store holds 'decimal' blocks too (schema v9), the same
// doubles packed (packed_fields.h).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/reading.h"

namespace rig::db::blocks {

// 1024 readings: about 74 kB of fields, so that a million readings are a thousand rows, and a
// page of `rig show` decodes one or two blocks.
constexpr std::size_t kReadingsPerBlock = 1024;

enum class Reference { kVector, kTotal };
std::string_view to_string(Reference reference);
std::size_t doubles_per_reading(Reference reference);

struct EncodedBlock {
  Reference reference = Reference::kVector;
  std::size_t count = 0;
  std::string labels;
  std::string sets;
  std::vector<std::byte> fields;
};

// Adds one reading to `block` (of its reference form): `values` are its doubles in the layout's
// order, doubles_per_reading() of them. The label is not checked here (encode() checks it; the
// CSV import's labels passed the label rule, which refuses a newline).
void append(EncodedBlock* block, std::string_view label, solver::ReadingSet set,
            std::span<const double> values);
// Empties `block` for the next readings, keeping its buffers' capacity.
void clear(EncodedBlock* block);

// The readings' reference form: all vectors or all totals (a file has one header).
Reference reference_of(std::span<const solver::ReadingPair> pairs);

// `pairs` must all have the reference form `reference`. Throws std::invalid_argument for a
// label with a newline, or a pair of the other form.
EncodedBlock encode(std::span<const solver::ReadingPair> pairs, Reference reference);

struct BlockView {
  std::string_view encoding = "f64";
  std::string_view reference;
  std::size_t count = 0;
  std::string_view labels;
  std::string_view sets;
  std::span<const std::byte> fields;
};

// Appends the block's readings to `out`. Throws Error (SQLITE_CORRUPT) when the block does not
// hold what its columns say: an encoding, count, label, set or size that disagree.
void decode(const BlockView& block, std::vector<solver::ReadingPair>* out);

}  // namespace rig::db::blocks
