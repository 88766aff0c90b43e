// Plane scans (`[[generate]] kind = "plane-scan"`): the sensor turned about each of its own
// axes in turn through 360 degrees in steps, and back, for the non-orthogonality of the sensor
// itself (Xu et al. 2012, eqs. 1-4; solver/include/rig/solver/orthogonality.h).
//
// How a sensor axis k is turned depends on the rig (its kinematic chain and limits):
//   1. a table axis that turns about sensor axis k at the zero attitude and can turn through
//      0..360 (continuous, or min <= 0 and max >= 360) scans it directly, the others at 0;
//   2. otherwise a full-turn axis is tipped onto sensor axis k by the axes inside it (each at
//      0, +90 or -90 within the limits; the smallest tilt first, then positive angles), and
//      scans at that tilt. With the default chain (outer +z continuous, middle +x and inner +y
//      within +-90): z by (phi, 0, 0), x by (phi, 0, 90), y by (phi, 90, 0);
//   3. otherwise the rig cannot do it: ProcedureError at the generator's line.
// Every rotation comes from drivers::attitude_rotation(), so the chain is never assumed.
//
// Labels: `scan-<axis>-f<angle>` on the forward pass 0, s, .., 360 and `scan-<axis>-b<angle>`
// on the return pass 360 - s, .., 0, the angle the turning table axis' angle in degrees: three
// digits (`scan-x-f030`) when the step is whole, else with as many decimals as the step needs
// (at most 6), e.g. `scan-z-f007.5` for a step of 7.5. Other code finds scan points by label
// (parse_scan_label()).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::procedures {

// One point of a plane scan, as its label says.
struct ScanPoint {
  char axis = 'z';         // 'x', 'y' or 'z': the sensor axis turned about
  double angle_deg = 0.0;  // the turning table axis' angle
  bool backward = false;   // on the return pass
};

// The point a label names; nullopt for any other label ("t1", "scan-w-f000", "scan-x-f12").
std::optional<ScanPoint> parse_scan_label(std::string_view label);

// "scan-x-f030"; `step_deg` decides the number format (see above). `axis` is 'x', 'y' or 'z'.
std::string scan_label(char axis, double angle_deg, bool backward, double step_deg);

// How the rig turns the sensor about one of its axes: `table_axis` (0 outer, 1 middle, 2 inner)
// goes 0..360 while the other two stay at `tilt`'s angles (tilt[table_axis] is 0).
struct ScanMotion {
  std::size_t table_axis = 0;
  drivers::Attitude tilt;
  int sense = 1;  // +1: the table axis turns the sensor about +k, -1: about -k
};

// The motion for sensor axis `axis` on `profile`, or nullopt with the reason in `why`.
std::optional<ScanMotion> scan_motion(char axis, const drivers::RigProfile& profile,
                                      std::string* why);

// Every attitude of the generator in run order: per axis as listed, forward then (when asked)
// back. Throws ProcedureError (file `file`, the generator's line) when the rig cannot turn one
// of the axes through 360 degrees.
std::vector<PlannedAttitude> plane_scan_attitudes(const PlaneScanGenerator& generator,
                                                  const drivers::RigProfile& profile,
                                                  const std::string& file);

}  // namespace rig::procedures
