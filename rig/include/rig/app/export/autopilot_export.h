// Parameter files that autopilots load as they are (issue 15).
//
// Both autopilots take a symmetric soft-iron matrix; rig's correction F^ = M (Fm - b) has a
// general M. By the polar decomposition M = R S (R a rotation, S symmetric positive definite)
// the autopilot gets S and b: |R S v| = |S v|, so its corrected total field is exactly rig's,
// and R, a mounting rotation, is for the autopilot's orientation parameter to carry.
//
//   ArduPilot (AP_Compass_Backend::correct_field): mag = mat (raw + offsets), raw in milligauss,
//     mat = [[DIA_X, ODI_X, ODI_Y], [ODI_X, DIA_Y, ODI_Z], [ODI_Y, ODI_Z, DIA_Z]]:
//     COMPASS_OFS = -b (mG), COMPASS_DIA/ODI from S.
//   PX4 (sensor_calibration/Magnetometer.hpp Correct()): scale (raw - offset), raw in gauss,
//     scale symmetric with XSCALE.. on the diagonal and ODIAG = (xy, xz, yz): CAL_MAGn_xOFF = b
//     (G), SCALE and ODIAG from S.
#pragma once

#include <string>

#include "rig/app/export/export_formats.h"
#include "rig/solver/reading.h"

namespace rig::app {

// M = R S. Throws std::invalid_argument when det M <= 0 (R would be a reflection, which no
// autopilot's orientation can represent) or M is not finite.
struct PolarSplit {
  solver::Mat3 rotation = solver::Mat3::Identity();   // R
  solver::Mat3 symmetric = solver::Mat3::Identity();  // S
  double angle_deg = 0;                               // of R
  solver::Vec3 axis = solver::Vec3::UnitZ();          // of R, unit (sensor frame)
};
PolarSplit polar_split(const solver::Mat3& M);

// The limits each autopilot applies, from its source (docs/export-format.md):
// ArduPilot's calibrator accepts 0.2 < DIA < 5, |ODI| < 1 and |OFS| below COMPASS_OFFS_MAX
// (1800 mG by default), and the arming check refuses |OFS| (the vector's length) above it.
inline constexpr double kArdupilotDiagonalMin = 0.2;
inline constexpr double kArdupilotDiagonalMax = 5.0;
inline constexpr double kArdupilotOffDiagonalMax = 1.0;
inline constexpr double kArdupilotOffsetsMax_mG = 1800;
// PX4's parameter definitions give CAL_MAGn_xSCALE the range 0.1 .. 3.0 (set_scale() also
// refuses a scale <= 0); offsets and off-diagonals only have to be finite.
inline constexpr double kPx4ScaleMin = 0.1;
inline constexpr double kPx4ScaleMax = 3.0;
inline constexpr int kPx4MaxInstance = 3;  // CAL_MAG0 .. CAL_MAG3 (4 magnetometers)
inline constexpr int kArdupilotMaxInstance = 3;

ExportText export_ardupilot(const Report& report, const ExportOptions& options);
ExportText export_px4(const Report& report, const ExportOptions& options, const RawReadings& raw);

}  // namespace rig::app
