// What `rig export` may be asked beyond the format: the autopilot's compass instance, the units
// the deployed firmware reads, and the C header's symbols. Each applies to some formats only;
// check_export_options() refuses the others (docs/export-format.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "rig/solver/reading.h"

namespace rig::app {

// The unit of the raw readings a deployed sensor's firmware feeds the correction, and of what
// comes out. LSB is the sensor's raw count: lsb_per_gauss says how many counts one gauss is
// (the figure magnetometer datasheets give as "sensitivity", e.g. 1090 LSB/G for an HMC5883L
// at its default gain).
enum class FieldUnit { kNanotesla, kMicrotesla, kMilligauss, kGauss, kLsb };
std::optional<FieldUnit> field_unit_from_string(std::string_view name);
std::string_view to_string(FieldUnit unit);

struct OutputUnits {
  FieldUnit unit = FieldUnit::kNanotesla;
  double lsb_per_gauss = 0;  // kLsb only, > 0

  // nT in one unit: b in these units is b_nT / nT_per_unit(); M is dimensionless.
  double nT_per_unit() const;
  // "nT", "uT", "mG", "G", or "LSB (1090 LSB/G)".
  std::string label() const;
};

// Parses --units and --lsb-per-unit together. Throws std::invalid_argument when one is given
// without the other (LSB needs its sensitivity; a sensitivity means nothing in another unit),
// for an unknown unit, or for a sensitivity that is not a positive finite number.
OutputUnits output_units(const std::optional<std::string>& units,
                         const std::optional<double>& lsb_per_gauss);

enum class CType { kDouble, kFloat };

struct ExportOptions {
  // ardupilot: compass 1..3 (1 has no number: COMPASS_OFS_X, 2 is COMPASS_OFS2_X);
  // px4: CAL_MAG0..CAL_MAG3. Absent: the first compass (ardupilot 1, px4 0).
  std::optional<int> instance;
  std::optional<OutputUnits> units;          // c-header, csv; absent: nT
  std::optional<std::string> symbol_prefix;  // c-header; absent: "rig_calibration_"
  std::optional<CType> c_type;               // c-header; absent: double
  // ardupilot: the orientation the vehicle applies before the calibration (COMPASS_ORIENTn,
  // or AHRS_ORIENTATION for an internal compass), an AP_Math Rotation name; absent: NONE.
  std::optional<std::string> orientation;
  // px4: the vehicle's MAVLink system id, which QGroundControl checks on every line.
  std::optional<int> vehicle_id;
  // Above this angle the rotation R of M = R S (autopilot exports) is warned about.
  double rotation_warning_deg = 1.0;
};

inline constexpr std::string_view kDefaultSymbolPrefix = "rig_calibration_";

}  // namespace rig::app
