// The simulated reference magnetometer (lab_drift.h): the lab field at its fixed place, the
// drift times its gradient factor, its own seeded noise, one new sample each 1/rate seconds.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "rig/drivers/lab_drift.h"

namespace rig::drivers::sim {

class LabReference {
 public:
  struct Sample {
    std::uint64_t counter = 0;
    Eigen::Vector3d field_nt = Eigen::Vector3d::Zero();
  };

  LabReference(const ReferenceTruth& truth, const Eigen::Vector3d& lab_field_nt,
               std::uint64_t seed);
  const Sample& sample(double now, LabDrift& drift);

 private:
  ReferenceTruth truth_;
  Eigen::Vector3d lab_field_nt_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Sample sample_;
  bool sampled_ = false;
};

}  // namespace rig::drivers::sim
