// What PX4 does not apply of a parameter file (issue 23). Private to rig/app.
//
// PX4's calibration::Magnetometer (src/lib/sensor_calibration/Magnetometer.cpp) takes a group
// of CAL_MAGn values only when it differs from the current one by more than a threshold:
// set_offset(), set_scale() and set_offdiagonal() test Vector3f(current - new).longerThan(t),
// |current - new|^2 > t^2 in float. The older versions use t = 0.01 for all three groups
// (gauss for offsets, unitless otherwise); the newer ones 0.005 G for offsets and 0.01 for
// scale and off-diagonals. After a boot the current values are Reset()'s: zero offsets and
// an identity scale, so a group within its threshold of those defaults is never applied.
#pragma once

#include <string>
#include <vector>

#include "rig/app/export/export_formats.h"

namespace rig::app::internal {

struct Px4Values {
  solver::Vec3 offsets_G;     // CAL_MAGn_xOFF
  solver::Vec3 scale;         // CAL_MAGn_xSCALE
  solver::Vec3 off_diagonal;  // CAL_MAGn_xODIAG: (xy, xz, yz)
};

struct Px4Rule {
  const char* versions;  // which PX4 versions apply it, for a person
  float offset_G, scale, off_diagonal;
};
// The older rule first, then the newer.
const std::vector<Px4Rule>& px4_rules();

// For each rule under which a group stays at its default: a warning naming the parameters,
// their distance from the default against the threshold, and the vehicle's total-field error
// then (RMS and max over the fit's readings, from the session's raw readings), beside what
// the file's values give. Empty when PX4 applies everything.
std::vector<std::string> px4_kept_defaults(const Report& report, const RawReadings& raw,
                                           const std::string& prefix, const Px4Values& values,
                                           const solver::Mat3& symmetric);

}  // namespace rig::app::internal
