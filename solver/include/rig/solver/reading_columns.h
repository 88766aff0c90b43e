// A session's readings held once, as columns (issue 25): what the store decodes its blocks
// into and what fit() reads, so that a fit of 10^6 readings holds about 100 bytes a reading
// (the doubles once, the labels in one buffer) instead of a 128-byte ReadingPair each and then
// a copy of the fit set's fields. Units as ReadingPair's: nT and degrees.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/reading.h"

namespace rig::solver {

class ReadingColumns {
 public:
  ReadingColumns() = default;
  explicit ReadingColumns(const std::vector<ReadingPair>& pairs);

  // Sizes the columns for `count` readings (asking for huge pages: huge_pages.h).
  void reserve(std::size_t count, std::size_t label_bytes = 0);
  void push_back(const ReadingPair& pair);

  std::size_t size() const { return sets_.size(); }
  bool empty() const { return sets_.empty(); }

  std::string_view label(std::size_t i) const {
    const std::size_t begin = i == 0 ? 0 : label_ends_[i - 1];
    return std::string_view(labels_).substr(begin, label_ends_[i] - begin);
  }
  ReadingSet set(std::size_t i) const { return sets_[i]; }
  Attitude attitude(std::size_t i) const {
    return {attitudes_[3 * i], attitudes_[3 * i + 1], attitudes_[3 * i + 2]};
  }
  bool has_reference_vector(std::size_t i) const { return has_vector_[i] != 0; }
  // F (zero where only a total is known), Fm and |F|: 3 x n and n, column i reading i.
  Eigen::Map<const Eigen::Matrix3Xd> reference() const { return columns(reference_); }
  Eigen::Map<const Eigen::Matrix3Xd> measured() const { return columns(measured_); }
  Eigen::Map<const Eigen::VectorXd> reference_total() const {
    return {totals_.data(), static_cast<Eigen::Index>(totals_.size())};
  }

  // Reading i as a pair, for the callers that take pairs (a composition, a small session).
  ReadingPair pair(std::size_t i) const;
  std::vector<ReadingPair> pairs() const;

 private:
  Eigen::Map<const Eigen::Matrix3Xd> columns(const std::vector<double>& values) const {
    return {values.data(), 3, static_cast<Eigen::Index>(values.size() / 3)};
  }

  std::string labels_;                   // every label, one after the other
  std::vector<std::size_t> label_ends_;  // where label i ends in labels_
  std::vector<ReadingSet> sets_;
  std::vector<char> has_vector_;
  std::vector<double> attitudes_;  // phi, gamma, theta of each reading, degrees
  std::vector<double> reference_;  // x, y, z of each reading
  std::vector<double> measured_;
  std::vector<double> totals_;
};

}  // namespace rig::solver
