#include "sensor_slots.h"

#include <cmath>

namespace rig::drivers::sim {

MagneticTruth slot_truth(const MagneticTruth& base, std::size_t slot, std::uint64_t seed) {
  if (slot == 0) return base;
  // A stream of its own per slot: adding a slot changes no other slot's truth.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + slot);
  std::normal_distribution<double> n(0.0, 1.0);
  MagneticTruth t = base;
  for (Eigen::Index k = 0; k < 3; ++k) {
    t.offset_nt(k) += 25.0 * n(rng);
    t.scale(k) += 0.002 * n(rng);
    t.hard_iron_nt(k) += 40.0 * n(rng);
  }
  t.non_orthogonality = non_orthogonality_from_angles(0.05 * n(rng), 0.05 * n(rng), 0.05 * n(rng));
  t.lab_field_nt += kFieldGradientNtPerM * (kSlotSpacingM * static_cast<double>(slot));
  return t;
}

SensorSlots::SensorSlots(const RigProfile& profile, const MagneticTruth& base, std::uint64_t seed) {
  for (std::size_t i = 1; i < profile.magnetometers.size(); ++i) {
    sensors_.push_back({slot_truth(base, i, seed),
                        profile.magnetometers[i].mounting,
                        std::mt19937_64(seed + 7919 * i),
                        {},
                        false});
  }
}

Eigen::Vector3d SensorSlots::expected_field(std::size_t slot, const Eigen::Matrix3d& rotation,
                                            bool carrier) const {
  const Sensor& s = at(slot);
  return s.truth.expected_field(rotation * s.mounting, carrier);
}

const SensorSample& SensorSlots::sample(std::size_t slot, const Eigen::Matrix3d& rotation,
                                        bool carrier, double now, const Eigen::Vector3d& drift_nt) {
  Sensor& s = at(slot);
  const auto counter = static_cast<std::uint64_t>(std::floor(now * s.truth.sample_rate_hz));
  if (!s.sampled || counter != s.sample.counter) {
    MagneticTruth moved = s.truth;
    moved.lab_field_nt += drift_nt;
    Eigen::Vector3d field = moved.expected_field(rotation * s.mounting, carrier);
    for (Eigen::Index k = 0; k < 3; ++k) field(k) += s.truth.noise_nt * unit_noise_(s.rng);
    s.sample.counter = counter;
    s.sample.field_nt = field;
    s.sample.temperature_c =
        s.truth.temperature_c + s.truth.temperature_noise_c * unit_noise_(s.rng);
    s.sampled = true;
  }
  return s.sample;
}

}  // namespace rig::drivers::sim
