#include "reading_blocks.h"

#include <sqlite3.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "packed_fields.h"
#include "rig/db/database.h"

namespace rig::db::blocks {
namespace {

void put_double(double value, std::byte* out) {
  auto bits = std::bit_cast<uint64_t>(value);
  for (int i = 0; i < 8; ++i) {
    out[i] = static_cast<std::byte>(bits & 0xff);
    bits >>= 8;
  }
}

double get_double(const std::byte* in) {
  uint64_t bits = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&bits, in, 8);
  } else {
    for (int i = 7; i >= 0; --i) bits = (bits << 8) | static_cast<uint64_t>(in[i]);
  }
  return std::bit_cast<double>(bits);
}

[[noreturn]] void corrupt(const std::string& what) {
  throw Error("a block of imported readings " + what + " (a damaged or hand-edited database?)",
              SQLITE_CORRUPT);
}

}  // namespace

std::string_view to_string(Reference reference) {
  return reference == Reference::kVector ? "vector" : "total";
}

std::size_t doubles_per_reading(Reference reference) {
  return reference == Reference::kVector ? 9 : 7;
}

Reference reference_of(std::span<const solver::ReadingPair> pairs) {
  return pairs.empty() || pairs.front().has_reference_vector() ? Reference::kVector
                                                               : Reference::kTotal;
}

void append(EncodedBlock* block, std::string_view label, solver::ReadingSet set,
            std::span<const double> values) {
  if (block->count) block->labels += '\n';
  block->labels += label;
  block->sets += set == solver::ReadingSet::kFit ? 'f' : 't';
  const std::size_t at = block->fields.size();
  block->fields.resize(at + 8 * values.size());
  for (std::size_t k = 0; k < values.size(); ++k) put_double(values[k], &block->fields[at + 8 * k]);
  ++block->count;
}

void clear(EncodedBlock* block) {
  block->count = 0;
  block->labels.clear();
  block->sets.clear();
  block->fields.clear();
}

EncodedBlock encode(std::span<const solver::ReadingPair> pairs, Reference reference) {
  EncodedBlock block;
  block.reference = reference;
  block.fields.reserve(8 * doubles_per_reading(reference) * pairs.size());
  block.sets.reserve(pairs.size());
  std::size_t label_bytes = 0;
  for (const auto& pair : pairs) label_bytes += pair.label.size() + 1;
  block.labels.reserve(label_bytes);
  for (const solver::ReadingPair& pair : pairs) {
    if (pair.label.find('\n') != std::string::npos)
      throw std::invalid_argument("reading label '" + pair.label + "' holds a newline");
    if (pair.has_reference_vector() != (reference == Reference::kVector))
      throw std::invalid_argument("reading '" + pair.label +
                                  "' has another reference form than the readings before it");
    const solver::Attitude& a = pair.attitude;
    const solver::Vec3& m = pair.measured_nT;
    if (reference == Reference::kVector) {
      const solver::Vec3& r = *pair.reference_nT;
      const double values[] = {a.phi_deg, a.gamma_deg, a.theta_deg, r(0), r(1),
                               r(2),      m(0),        m(1),        m(2)};
      append(&block, pair.label, pair.set, values);
    } else {
      const double values[] = {a.phi_deg, a.gamma_deg, a.theta_deg, pair.reference_total_nT,
                               m(0),      m(1),        m(2)};
      append(&block, pair.label, pair.set, values);
    }
  }
  return block;
}

void decode(const BlockView& block, std::vector<solver::ReadingPair>* out) {
  Reference reference = Reference::kVector;
  if (block.reference == "total") {
    reference = Reference::kTotal;
  } else if (block.reference != "vector") {
    corrupt("has the reference form '" + std::string(block.reference) + "'");
  }
  const std::size_t stride = doubles_per_reading(reference);
  if (block.sets.size() != block.count)  // before unpacking: count sizes what it allocates
    corrupt("has " + std::to_string(block.sets.size()) + " sets for " +
            std::to_string(block.count) + " readings");
  std::vector<std::byte> unpacked;
  std::span<const std::byte> fields = block.fields;
  if (block.encoding == "decimal") {
    unpacked = unpack_decimal(block.fields, block.count, stride);
    fields = unpacked;
  } else if (block.encoding != "f64") {
    corrupt("has the encoding '" + std::string(block.encoding) + "'");
  }
  if (fields.size() != 8 * stride * block.count)
    corrupt("has " + std::to_string(fields.size()) + " bytes of fields for " +
            std::to_string(block.count) + " readings");
  std::string_view labels = block.labels;
  const std::byte* in = fields.data();
  const auto next = [&in] {
    const double value = get_double(in);
    in += 8;
    return value;
  };
  for (std::size_t i = 0; i < block.count; ++i) {
    const std::size_t end = labels.find('\n');
    if ((end == std::string_view::npos) != (i + 1 == block.count))
      corrupt("has labels that do not match its count of " + std::to_string(block.count));
    std::string label(labels.substr(0, end));
    labels.remove_prefix(end == std::string_view::npos ? labels.size() : end + 1);
    const char set_char = block.sets[i];
    if (set_char != 'f' && set_char != 't')
      corrupt("has the set '" + std::string(1, set_char) + "'");
    const solver::ReadingSet set =
        set_char == 'f' ? solver::ReadingSet::kFit : solver::ReadingSet::kTest;
    solver::Attitude attitude;
    attitude.phi_deg = next();
    attitude.gamma_deg = next();
    attitude.theta_deg = next();
    // One value a statement: the order of a constructor's arguments is unspecified.
    solver::Vec3 reference_nT;
    double total_nT = 0;
    if (reference == Reference::kVector) {
      for (int k = 0; k < 3; ++k) reference_nT(k) = next();
    } else {
      total_nT = next();
    }
    solver::Vec3 measured_nT;
    for (int k = 0; k < 3; ++k) measured_nT(k) = next();
    if (reference == Reference::kVector) {
      out->push_back(
          solver::make_vector_pair(std::move(label), set, attitude, reference_nT, measured_nT));
    } else {
      out->push_back(
          solver::make_scalar_pair(std::move(label), set, attitude, total_nT, measured_nT));
    }
  }
}

}  // namespace rig::db::blocks
