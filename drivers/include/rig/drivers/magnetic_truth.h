// What the simulated magnetometer sees: the lab field, the sensor's own errors and the
// carrier's hard and soft iron (Xu et al. 2012, seeds/). All fields in nT.
//
// The model, exactly (R = attitude_rotation(profile kinematics, true attitude), sensor frame
// <- table frame is R^T):
//   F  = R^T B                                 ideal sensor-frame field, B in the table frame
//   carrier absent:   Fm = S C F + o + n
//   carrier present:  Fm = S (K (C F + Fc) + Fc) + o + n
// C: non-orthogonality, rows = direction cosines of the sensor's x, y, z axes (eq. 4);
// K: soft iron, identity when there is none (eq. 14; K already holds the "+1" diagonal);
// Fc: hard iron (eq. 14-15, which read Fm - Fc = K (C F + Fc)); S = diag(scale factors);
// o: offsets; n: white Gaussian noise, noise_nt per axis.
// Temperature (issue 31): at the sensor's temperature T, with dT = T - T0 per axis,
//   o(T) = o0 + o1 dT + o2 dT^2,   S(T) = S0 (1 + s1 dT)
// (o0 = offset_nt, S0 = scale); the carrier's iron does not change with temperature.
// With S = I and o = 0 this is the paper's eq. 15, i.e. Fm = A (C F) + b, A = K, b = (K + I) Fc
// in terms of the carrier-free reading. With S and o the carrier-free reading F0 = S C F + o
// still maps affinely: Fm = S K S^-1 (F0 - o) + S (K + I) Fc + o.
//
// Soft iron from an induced dipole (eqs. 5-10): a block of volume V at position p (metres,
// sensor frame, from the sensor to the block) with effective susceptibilities lambda (eqs.
// 8-10: M = lambda V (F + Fc) / mu0) produces at the sensor the dipole field of eqs. 5-7,
//   B_d = V / (4 pi |p|^3) (3 u u^T - I) diag(lambda) (F + Fc),  u = p / |p|
// so K = I + V / (4 pi |p|^3) (3 u u^T - I) diag(lambda).
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>

namespace rig::drivers {

struct MagneticTruth {
  Eigen::Vector3d lab_field_nt{-17811.0, 24485.0, 35504.0};  // paper, Table 1 at (0,0,0)
  Eigen::Vector3d offset_nt{35.0, -20.0, 15.0};
  Eigen::Vector3d scale{1.002, 0.998, 1.001};
  Eigen::Matrix3d non_orthogonality = Eigen::Matrix3d::Identity();  // C
  Eigen::Vector3d hard_iron_nt{700.0, 500.0, 400.0};                // Fc
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();          // K
  std::string carrier_output = "carrier";  // fixture output that brings the carrier in
  double noise_nt = 1.5;                   // standard deviation per axis
  double sample_rate_hz = 20.0;
  double temperature_c = 23.0;  // the sensor's, when the rig has no chamber; the chamber's start
  double temperature_noise_c = 0.02;
  double angle_noise_deg = 0.0005;  // measured-angle noise of the turntable encoders
  // A fixed error of the turntable's angles (issue 27): the sensor is at the reported angles plus
  // this (outer, middle, inner, degrees), an encoder zero or a chain the profile misstates. The
  // table reports the angle it was commanded to, so nothing but the fit's residuals can show it.
  std::array<double, 3> attitude_offset_deg{0.0, 0.0, 0.0};
  std::array<double, 3> start_attitude_deg{10.0, 2.0, -3.0};  // where the table is at power-on
  // The temperature model above; all zero by default (a sensor without a tempco).
  double reference_temperature_c = 20.0;                           // T0
  Eigen::Vector3d offset_tempco_nt_c = Eigen::Vector3d::Zero();    // o1, nT/C
  Eigen::Vector3d offset_tempco2_nt_c2 = Eigen::Vector3d::Zero();  // o2, nT/C^2
  Eigen::Vector3d scale_tempco_per_c = Eigen::Vector3d::Zero();    // s1, 1/C
  // The simulated thermal chamber (sim/thermal_chamber.h), when the profile has one: the
  // first-order time constants of its air following its (ramp-limited) setpoint and of the
  // sensor following the air, and a hunting of the air around the setpoint (amplitude, period)
  // for a chamber that never settles.
  double chamber_lag_s = 120.0;
  double sensor_lag_s = 300.0;
  double chamber_hunt_c = 0.0;
  double chamber_hunt_period_s = 600.0;

  Eigen::Vector3d offset_at(double temperature_c) const;  // o(T)
  Eigen::Vector3d scale_at(double temperature_c) const;   // S(T)
  // Noise-free Fm for a sensor rotation R (sensor -> table), with or without the carrier, with
  // the sensor at `temperature_c` (default: the truth's fixed temperature_c).
  Eigen::Vector3d expected_field(const Eigen::Matrix3d& rotation, bool carrier) const;
  Eigen::Vector3d expected_field(const Eigen::Matrix3d& rotation, bool carrier,
                                 double temperature_c) const;
};

// The defaults above, with C from small non-orthogonality angles and a mild soft iron.
MagneticTruth default_truth();

// C from three small angles in degrees: the y axis leans by a toward x in the xy plane; the z
// axis leans by b toward x and by c toward y. Rows are unit vectors (eq. 4).
Eigen::Matrix3d non_orthogonality_from_angles(double a_deg, double b_deg, double c_deg);

// K from an induced dipole, as documented above.
Eigen::Matrix3d soft_iron_from_dipole(const Eigen::Vector3d& position_m, double volume_m3,
                                      const Eigen::Vector3d& susceptibility);

// Truth file (TOML; every key optional, unknown keys refused with file:line):
//   [field]    lab = [x, y, z]
//   [sensor]   offset = [..], scale = [..], non_orthogonality_deg = [a, b, c] or
//              c = [[..],[..],[..]], noise = nT, sample_rate = Hz, temperature = degC,
//              reference_temperature = T0 degC, offset_tempco = [..] nT/C,
//              offset_tempco2 = [..] nT/C^2, scale_tempco_ppm = [..] ppm/C
//   [chamber]  lag_s = s, sensor_lag_s = s, hunt = degC, hunt_period_s = s
//   [carrier]  output = "carrier", hard_iron = [..], soft_iron = [[..],[..],[..]] or
//              [carrier.dipole] position = [m, m, m], volume = m3, susceptibility = [..]
//   [turntable] angle_noise = deg, start = [phi, gamma, theta]
MagneticTruth parse_truth(const std::string& text, const std::string& source_name);
MagneticTruth load_truth(const std::filesystem::path& path);

}  // namespace rig::drivers
