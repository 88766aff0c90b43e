// The readings as columns (reading_columns.h).
#include "rig/solver/reading_columns.h"

#include "rig/solver/huge_pages.h"

namespace rig::solver {
namespace {

template <typename T>
void reserve_advised(std::vector<T>* values, std::size_t count) {
  values->reserve(count);
  advise_huge_pages(values->data(), values->capacity() * sizeof(T));
}

}  // namespace

ReadingColumns::ReadingColumns(const std::vector<ReadingPair>& pairs) {
  std::size_t label_bytes = 0;
  for (const ReadingPair& pair : pairs) label_bytes += pair.label.size();
  reserve(pairs.size(), label_bytes);
  for (const ReadingPair& pair : pairs) push_back(pair);
}

void ReadingColumns::reserve(std::size_t count, std::size_t label_bytes) {
  labels_.reserve(label_bytes);
  reserve_advised(&label_ends_, count);
  reserve_advised(&sets_, count);
  reserve_advised(&has_vector_, count);
  reserve_advised(&attitudes_, 3 * count);
  reserve_advised(&reference_, 3 * count);
  reserve_advised(&measured_, 3 * count);
  reserve_advised(&totals_, count);
}

void ReadingColumns::push_back(const ReadingPair& pair) {
  labels_ += pair.label;
  label_ends_.push_back(labels_.size());
  sets_.push_back(pair.set);
  has_vector_.push_back(pair.has_reference_vector() ? 1 : 0);
  attitudes_.insert(attitudes_.end(),
                    {pair.attitude.phi_deg, pair.attitude.gamma_deg, pair.attitude.theta_deg});
  const Vec3 reference = pair.reference_nT.value_or(Vec3::Zero());
  reference_.insert(reference_.end(), {reference.x(), reference.y(), reference.z()});
  measured_.insert(measured_.end(),
                   {pair.measured_nT.x(), pair.measured_nT.y(), pair.measured_nT.z()});
  totals_.push_back(pair.reference_total_nT);
}

ReadingPair ReadingColumns::pair(std::size_t i) const {
  ReadingPair out;
  out.label = std::string(label(i));
  out.set = sets_[i];
  out.attitude = attitude(i);
  if (has_reference_vector(i)) out.reference_nT = reference().col(static_cast<Eigen::Index>(i));
  out.reference_total_nT = totals_[i];
  out.measured_nT = measured().col(static_cast<Eigen::Index>(i));
  return out;
}

std::vector<ReadingPair> ReadingColumns::pairs() const {
  std::vector<ReadingPair> out;
  out.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) out.push_back(pair(i));
  return out;
}

}  // namespace rig::solver
