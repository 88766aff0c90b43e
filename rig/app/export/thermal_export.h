// What the exports carry of a thermal fit (issue 31). Private to rig/app.
//   c-header: the offsets' polynomial, the scale's tempco and T0, and
//             apply(measured, temperature_C, corrected):
//               F^ = M diag(1 / (1 + s1 dT)) (Fm - b(T)),  b(T) = b0 + b1 dT + b2 dT^2,
//             dT = T - T0: the same F^ = A(T)^-1 (Fm - b(T)) as solver/thermal.h, with M = A(T0)^-1
//             (diag(1 + s1 dT) A's inverse is A^-1 diag(1 / (1 + s1 dT))).
//   json:     the same coefficients, their standard errors, T0 and the range fitted.
//   others:   a warning that they carry the correction at T0 only.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rig/app/export/export_formats.h"
#include "rig/solver/thermal.h"

namespace rig::app::internal {

// The header's thermal arrays and its apply(), in the type `t` ("double"/"float") and the
// output unit; `literal` writes a C literal of that type.
void write_thermal_c_apply(std::ostream& out, const solver::ThermalResult& thermal,
                           const std::string& p, const std::string& t, const std::string& u,
                           double nT_per_unit, const std::function<std::string(double)>& literal);

nlohmann::json thermal_json(const solver::ThermalResult& thermal);

// For a format that carries M and b alone: what it leaves out, with the error it causes at the
// ends of the range fitted.
std::string thermal_left_out(const solver::ThermalResult& thermal, const char* format);

// PX4's magnetometer thermal compensation (PX4-Autopilot src/modules/temperature_compensation:
// temp_comp_params_mag*.yaml, TemperatureCompensation.cpp calc_thermal_offsets_3D;
// src/lib/sensor_calibration/Magnetometer.cpp Correct(): scale * (raw - thermal_offset -
// offset), raw in gauss): per axis a cubic of the offset in dT = clip(T, TMIN, TMAX) - TREF,
// TC_Mn_X0_i + X1_i dT + X2_i dT^2 + X3_i dT^3. With CAL_MAGn_xOFF = b(T0) that is rig's
// b(T) - b(T0): X0 = 0, X1 = b_T, X2 = b_T2, X3 = 0, TREF = T0, TMIN/TMAX the range fitted.
// `row(name, value, type)` writes one parameter (MAVLink type 6 int32, 9 real32). What PX4 will
// not apply (the scale's tempco; TC_Mn_ID, which rig cannot know) goes to `warnings`.
void px4_thermal_rows(const solver::ThermalResult& thermal, int instance,
                      const std::function<void(const std::string&, double, int)>& row,
                      std::vector<std::string>& warnings);

// The certificate's line (issue 31): the range the calibration holds over (the points fitted
// and the sensor temperatures seen), the model's order, T0, the tempcos with U (k = 2).
std::string certificate_temperature_text(const solver::ThermalResult& thermal);

}  // namespace rig::app::internal
