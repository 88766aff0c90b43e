// Simulated attitude-model sessions with known truth, from fixed seeds (tests only).
//
// The sensor and carrier are those of drivers/include/rig/drivers/magnetic_truth.h, written out
// here independently of the library, plus a mounting rotation Q between the frame the
// kinematic chain assumes and the sensor's own:
//   F  = Q R^T B               the field in the sensor's frame, R = rotation(attitude)
//   reference (no carrier):    Fr = S C F + o + n
//   carrier:                   Fm = S (K (C F + Fc) + Fc) + o + n
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver::testing {

// The lab field of the simulator's default truth (the paper's Table 1 at (0, 0, 0)), nT.
inline const Vec3 kLabField_nT{-17811.0, 24485.0, 35504.0};

inline double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Rows: unit directions of the sensor's axes (eq. 4); y leans by a toward x, z by b toward x
// and by c toward y.
inline Mat3 non_orthogonality(double a_deg, double b_deg, double c_deg) {
  const double sa = std::sin(radians(a_deg));
  const double sb = std::sin(radians(b_deg));
  const double sc = std::sin(radians(c_deg));
  Mat3 C;
  C.row(0) = Vec3(1, 0, 0);
  C.row(1) = Vec3(sa, std::cos(radians(a_deg)), 0);
  C.row(2) = Vec3(sb, sc, std::sqrt(1 - sb * sb - sc * sc));
  return C;
}

inline Mat3 axis_rotation(double angle_deg, const Vec3& axis) {
  return Eigen::AngleAxisd(radians(angle_deg), axis.normalized()).toRotationMatrix();
}

struct Sensor {
  Vec3 scale{1.002, 0.998, 1.001};
  Mat3 C = Mat3::Identity();
  Mat3 mounting = Mat3::Identity();  // Q
  Vec3 offset_nT{35.0, -20.0, 15.0};

  // The attitude model's A and b: Fr = A R^T B + b.
  Mat3 A() const { return scale.asDiagonal() * C * mounting; }
  const Vec3& b() const { return offset_nT; }
};

struct Carrier {
  Mat3 K = Mat3::Identity();  // soft iron, "+1" included
  Vec3 Fc_nT = Vec3::Zero();  // hard iron
};

// A mild soft iron and the simulator's default hard iron.
inline Carrier realistic_carrier() {
  Carrier c;
  c.K << 1.020, 0.005, -0.010,  //
      0.004, 0.985, 0.008,      //
      -0.006, 0.010, 1.030;
  c.Fc_nT << 700.0, 500.0, 400.0;
  return c;
}

// R^T B: the lab field in the table-assumed sensor frame at rotation R (sensor -> table).
inline Vec3 sensor_frame_field(const Mat3& R, const Vec3& lab_nT) { return R.transpose() * lab_nT; }

inline Vec3 reference_reading(const Sensor& s, const Vec3& F_chain) {
  return s.scale.asDiagonal() * (s.C * (s.mounting * F_chain)) + s.offset_nT;
}

inline Vec3 carrier_reading(const Sensor& s, const Carrier& c, const Vec3& F_chain) {
  const Vec3 inner = c.K * (s.C * (s.mounting * F_chain) + c.Fc_nT) + c.Fc_nT;
  return s.scale.asDiagonal() * inner + s.offset_nT;
}

inline Vec3 gaussian(std::mt19937& rng, double sigma_nT) {
  std::normal_distribution<double> n(0.0, sigma_nT);
  return {n(rng), n(rng), n(rng)};
}

// n_fit + n_test random attitudes (directions spread over the sphere), seeded.
inline std::vector<Attitude> random_attitudes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Attitude> out;
  for (int i = 0; i < n; ++i) out.push_back(random_attitude(rng));
  return out;
}

inline ReadingSet set_of(int i, int n_fit) {
  return i < n_fit ? ReadingSet::kFit : ReadingSet::kTest;
}
inline std::string label_of(int i, int n_fit) {
  return (i < n_fit ? "f" : "t") + std::to_string(i);
}

// The reference phase of a session: Fr = S C Q R^T B + o + noise at each attitude.
inline std::vector<OrientedReading> sensor_readings(const Sensor& sensor, int n_fit, int n_test,
                                                    double noise_nT, unsigned seed,
                                                    const Vec3& lab_nT = kLabField_nT) {
  const std::vector<Attitude> attitudes = random_attitudes(n_fit + n_test, seed);
  std::mt19937 rng(seed + 1000);
  std::vector<OrientedReading> out;
  for (int i = 0; i < n_fit + n_test; ++i) {
    const Mat3 R = rotation(attitudes[static_cast<std::size_t>(i)]);
    const Vec3 Fr =
        reference_reading(sensor, sensor_frame_field(R, lab_nT)) + gaussian(rng, noise_nT);
    out.push_back(
        {label_of(i, n_fit), set_of(i, n_fit), attitudes[static_cast<std::size_t>(i)], R, Fr});
  }
  return out;
}

inline FitOptions attitude_options(const Vec3& lab_nT = kLabField_nT,
                                   const Vec3& std_error_nT = Vec3::Zero()) {
  FitOptions options;
  options.model = Model::kAttitude;
  options.lab_field = LabField{lab_nT, std_error_nT, "test lab"};
  return options;
}

}  // namespace rig::solver::testing
