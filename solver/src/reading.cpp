// Value types: reading pairs and the reading-set names used at every interface.
#include "rig/solver/reading.h"

#include <utility>

namespace rig::solver {

std::string_view to_string(ReadingSet set) {
  switch (set) {
    case ReadingSet::kFit:
      return "fit";
    case ReadingSet::kTest:
      return "test";
  }
  return "fit";
}

std::optional<ReadingSet> reading_set_from_string(std::string_view text) {
  if (text == "fit") return ReadingSet::kFit;
  if (text == "test") return ReadingSet::kTest;
  return std::nullopt;
}

ReadingPair make_vector_pair(std::string label, ReadingSet set, Attitude attitude,
                             const Vec3& reference_nT, const Vec3& measured_nT) {
  ReadingPair pair;
  pair.label = std::move(label);
  pair.set = set;
  pair.attitude = attitude;
  pair.reference_nT = reference_nT;
  pair.reference_total_nT = reference_nT.norm();
  pair.measured_nT = measured_nT;
  return pair;
}

ReadingPair make_scalar_pair(std::string label, ReadingSet set, Attitude attitude,
                             double reference_total_nT, const Vec3& measured_nT) {
  ReadingPair pair;
  pair.label = std::move(label);
  pair.set = set;
  pair.attitude = attitude;
  pair.reference_total_nT = reference_total_nT;
  pair.measured_nT = measured_nT;
  return pair;
}

}  // namespace rig::solver
