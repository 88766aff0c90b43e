#include "rig/solver/coverage.h"
#include "scalar.h"

namespace rig::solver {

double direction_coverage(const std::vector<Vec3>& measured_nT, const Vec3& b_nT) {
  internal::CoverageCells cells;
  for (std::size_t i = 0; i < measured_nT.size() && !cells.full(); ++i)
    cells.add(measured_nT[i] - b_nT);
  return cells.share();
}

double direction_coverage(const std::vector<ReadingPair>& readings, const Vec3& b_nT) {
  internal::CoverageCells cells;
  for (std::size_t i = 0; i < readings.size() && !cells.full(); ++i)
    if (readings[i].set == ReadingSet::kFit) cells.add(readings[i].measured_nT - b_nT);
  return cells.share();
}

double direction_coverage(const ReadingColumns& readings, const Vec3& b_nT) {
  internal::CoverageCells cells;
  const auto measured = readings.measured();
  for (std::size_t i = 0; i < readings.size() && !cells.full(); ++i)
    if (readings.set(i) == ReadingSet::kFit)
      cells.add(measured.col(static_cast<Eigen::Index>(i)) - b_nT);
  return cells.share();
}

}  // namespace rig::solver
