// The simulator's magnetometers after the first (issue 29): each slot of the profile is a sensor
// of its own, with its own seeded truth (errors, noise, its place in the lab's field gradient)
// and its own noise stream, sampled at the attitude the table is at through its mounting. The
// first slot stays SimRig's own sensor, so that a one-sensor simulation is what it always was.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "rig/drivers/magnetic_truth.h"
#include "rig/drivers/profile.h"

namespace rig::drivers::sim {

struct SensorSample {
  std::uint64_t counter = 0;
  Eigen::Vector3d field_nt = Eigen::Vector3d::Zero();
  double temperature_c = 0.0;
};

// The truth of slot `slot` of a batch: slot 0 is `base` itself; every other slot has its own
// offsets, scale factors, non-orthogonality and hard iron, drawn from `seed` and the slot, and
// sits kSlotSpacingM further along the table's x axis in a lab field gradient of
// kFieldGradientNtPerM (nT/m, per axis of the field).
MagneticTruth slot_truth(const MagneticTruth& base, std::size_t slot, std::uint64_t seed);
inline constexpr double kSlotSpacingM = 0.05;
inline const Eigen::Vector3d kFieldGradientNtPerM{120.0, -80.0, 60.0};

class SensorSlots {
 public:
  // Slots 1 .. N-1 of the profile.
  SensorSlots(const RigProfile& profile, const MagneticTruth& base, std::uint64_t seed);

  std::size_t size() const noexcept { return sensors_.size() + 1; }  // with the first
  // `slot` >= 1; `rotation`: the table's sensor-mount rotation at its true attitude; `drift_nt`:
  // the lab field's drift at `now`, added to the slot's lab field.
  const SensorSample& sample(std::size_t slot, const Eigen::Matrix3d& rotation, bool carrier,
                             double now, const Eigen::Vector3d& drift_nt = Eigen::Vector3d::Zero());
  Eigen::Vector3d expected_field(std::size_t slot, const Eigen::Matrix3d& rotation,
                                 bool carrier) const;
  void set_noise(std::size_t slot, double noise_nt) { at(slot).truth.noise_nt = noise_nt; }

 private:
  struct Sensor {
    MagneticTruth truth;
    Eigen::Matrix3d mounting;
    std::mt19937_64 rng;
    SensorSample sample;
    bool sampled = false;
  };
  Sensor& at(std::size_t slot) { return sensors_.at(slot - 1); }
  const Sensor& at(std::size_t slot) const { return sensors_.at(slot - 1); }

  std::vector<Sensor> sensors_;
  std::normal_distribution<double> unit_noise_{0.0, 1.0};
};

}  // namespace rig::drivers::sim
