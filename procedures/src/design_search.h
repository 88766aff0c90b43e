// The exchange search of design.h: candidates on a grid inside the limits, a fit set of n of
// them chosen on the model's information matrix and a rough rig time, and test attitudes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/design.h"
#include "rig/procedures/motion.h"
#include "rig/solver/prediction.h"

namespace rig::procedures::internal {

struct DesignCandidate {
  drivers::Attitude attitude;   // on the grid, rounded to 0.01 degrees, inside the limits
  Eigen::Vector3d field_nT;     // what the sensor sees there (R^T B)
  Eigen::MatrixXd information;  // solver::point_information() at one sample
};

class DesignSearch {
 public:
  DesignSearch(const DesignRequest& request, const drivers::RigProfile& profile,
               const Eigen::Vector3d& field_nT, const solver::DesignNoise& noise, int max_samples);

  const std::vector<DesignCandidate>& candidates() const noexcept { return candidates_; }
  // n candidates (indices) by exchange from a spread start; deterministic.
  std::vector<std::size_t> select(int n) const;
  // `count` candidates whose directions are furthest from `fit`'s and each other's.
  std::vector<std::size_t> test_set(const std::vector<std::size_t>& fit, int count) const;

 private:
  double objective(const std::vector<std::size_t>& set, const Eigen::MatrixXd& information) const;
  double tour_s(const std::vector<std::size_t>& set) const;
  double noise_scale(double samples) const;
  double move_s(std::size_t from, std::size_t to) const {
    return moves_s_[from * candidates_.size() + to];
  }  // sigma of the mean of `samples` over one sample's

  DesignRequest request_;
  AxisLimitsSet limits_;
  int phases_ = 2;
  double field_norm_nT_ = 0;
  double white2_ = 0, floor2_ = 0;  // the noisiest axis', nT^2
  int max_samples_ = 1;
  std::vector<DesignCandidate> candidates_;
  // Move times between candidates (row-major, float: the exchange's tours read them millions of
  // times) and from home.
  std::vector<float> moves_s_;
  std::vector<float> from_home_s_;
};

}  // namespace rig::procedures::internal
