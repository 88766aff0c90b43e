// Simulated calibrations with known truth, from fixed seeds (tests only).
//
// An attitude (phi, gamma, theta) turns the sensor by R = Rz(phi) Ry(gamma) Rx(theta); the
// reference F is the site field expressed in the sensor frame, R^T F_site, and the sensor
// measures Fm = A F + b + noise (paper eq. 15) with Gaussian noise on each axis.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rig/solver/fit.h"

namespace rig::solver::testing {

// A mid-latitude site field, |F| ~ 48 700 nT.
inline const Vec3 kSiteField_nT{19500, 1200, 44600};

struct Truth {
  Mat3 A;
  Vec3 b;
};

// A realistic carrier: gains within a few percent of 1, cross terms ~1e-2, hard iron of
// hundreds of nT.
inline Truth realistic_truth() {
  Truth truth;
  truth.A << 1.021, 0.012, -0.008,  //
      0.015, 0.987, 0.011,          //
      -0.006, 0.018, 1.034;
  truth.b << 350.0, -220.0, 480.0;
  return truth;
}

inline Mat3 rotation(const Attitude& a) {
  const double k = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(a.phi_deg * k, Vec3::UnitZ()) *
          Eigen::AngleAxisd(a.gamma_deg * k, Vec3::UnitY()) *
          Eigen::AngleAxisd(a.theta_deg * k, Vec3::UnitX()))
      .toRotationMatrix();
}

// Attitudes whose field directions are spread uniformly over the sphere.
inline Attitude random_attitude(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double to_deg = 180.0 / std::numbers::pi;
  return {180.0 + 180.0 * unit(rng), std::asin(unit(rng)) * to_deg, 180.0 * unit(rng)};
}

struct Simulation {
  Truth truth = realistic_truth();
  double noise_nT = 10.0;
  bool vector_reference = true;  // false: only |F| is given (scalar model)
};

inline ReadingPair simulate_reading(const Simulation& sim, const std::string& label, ReadingSet set,
                                    const Attitude& attitude, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sim.noise_nT);
  const Vec3 F = rotation(attitude).transpose() * kSiteField_nT;
  const Vec3 Fm = sim.truth.A * F + sim.truth.b + Vec3(noise(rng), noise(rng), noise(rng));
  return sim.vector_reference ? make_vector_pair(label, set, attitude, F, Fm)
                              : make_scalar_pair(label, set, attitude, F.norm(), Fm);
}

inline std::vector<ReadingPair> simulate(const Simulation& sim, int n_fit, int n_test,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ReadingPair> readings;
  for (int i = 0; i < n_fit + n_test; ++i) {
    const bool fit_set = i < n_fit;
    readings.push_back(simulate_reading(sim, (fit_set ? "f" : "t") + std::to_string(i),
                                        fit_set ? ReadingSet::kFit : ReadingSet::kTest,
                                        random_attitude(rng), rng));
  }
  return readings;
}

inline const Parameter& parameter(const FitResult& result, const std::string& name) {
  for (const Parameter& p : result.parameters) {
    if (p.name == name) return p;
  }
  throw std::out_of_range("no parameter " + name);
}

}  // namespace rig::solver::testing
