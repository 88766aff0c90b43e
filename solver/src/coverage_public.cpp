#include "rig/solver/coverage.h"

#include "scalar.h"

namespace rig::solver {

double direction_coverage(const std::vector<Vec3>& measured_nT, const Vec3& b_nT) {
  Eigen::Matrix3Xd columns(3, static_cast<Eigen::Index>(measured_nT.size()));
  for (std::size_t i = 0; i < measured_nT.size(); ++i)
    columns.col(static_cast<Eigen::Index>(i)) = measured_nT[i];
  return internal::sphere_coverage(columns, b_nT);
}

}  // namespace rig::solver
