// The lab field's drift, as the simulator makes it (issue 28): one time series in the lab
// (table) frame, added to the lab field that the table's sensor sees and seen, times a gradient
// factor, by a simulated reference magnetometer at a fixed place beside the rig. Every part is
// seeded and a function of the simulator's clock alone (simulated seconds, --speed applies), so
// the same seed gives the same series however often, or by whom, it is read.
//
//   d(t) = W(t) + A u (sin(2 pi t / P + phi) - sin(phi)) + sum of disturbances active at t
//   W: a random walk, per axis N(0, walk^2 dt / 60 s) per step of dt = 1 s, linear in between;
//   A: the diurnal amplitude along u = (0.6, 0, 0.8), period P = 86 400 s, phase phi seeded;
//   a disturbance adds (dx, dy, dz) from t0 for `duration` seconds (a lift, a car).
// d(0) = 0: the field at power-on is the truth's lab field.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace rig::drivers {

struct Disturbance {
  double t0_s = 0.0;        // simulated seconds since the simulator started
  double duration_s = 0.0;  // > 0
  Eigen::Vector3d step_nt = Eigen::Vector3d::Zero();
};

struct LabDriftOptions {
  double walk_nt_per_sqrt_min = 0.0;  // --drift-walk
  double diurnal_nt = 0.0;            // --drift-diurnal: amplitude
  std::vector<Disturbance> disturbances;

  bool any() const noexcept {
    return walk_nt_per_sqrt_min > 0.0 || diurnal_nt > 0.0 || !disturbances.empty();
  }
};

// The simulated reference magnetometer (a variometer): fixed, aligned with the lab frame,
// without the sensor errors of the one on the table. It reads the lab field plus
// gradient * d(t) plus its own white noise, at its own rate, on the registers of the profile's
// [reference_magnetometer] (served only when the profile has one).
struct ReferenceTruth {
  double noise_nt = 0.2;  // per axis, 1 sigma of one sample
  double gradient = 1.0;  // the drift at the reference over the drift at the table
  double sample_rate_hz = 10.0;
};

// "T0:DURATION:DX,DY,DZ", seconds and nT, e.g. "300:60:20,0,0". Throws ProfileError (file
// "--disturbance") when malformed.
Disturbance parse_disturbance(std::string_view spec);

// The series d(t). Not thread-safe (the simulator reads it under its lock).
class LabDrift {
 public:
  LabDrift() = default;  // no drift
  LabDrift(LabDriftOptions options, std::uint64_t seed);

  // d(t) in nT, lab frame; zero before t = 0.
  Eigen::Vector3d at(double t_s);
  bool any() const noexcept { return options_.any(); }

  static constexpr double kStepS = 1.0;
  static constexpr double kDiurnalPeriodS = 86400.0;

 private:
  LabDriftOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  double phase_ = 0.0;
  std::vector<Eigen::Vector3d> walk_{Eigen::Vector3d::Zero()};  // W at k * kStepS
};

}  // namespace rig::drivers
