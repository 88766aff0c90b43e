// ArduPilot and PX4 parameter files (autopilot_export.h): the symmetric factor of the
// correction, in each autopilot's units and sign convention, checked against its limits.
#include "rig/app/export/autopilot_export.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "export/ardupilot_rotations.h"
#include "export/export_common.h"
#include "export/px4_thresholds.h"
#include "export/thermal_export.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/review/drift_report.h"

namespace rig::app {

namespace {

using solver::Mat3;
using solver::Vec3;

constexpr double kApPi = 3.14159265358979323846;
constexpr double kApNanoteslaPerMilligauss = 100;
constexpr double kApNanoteslaPerGauss = 1e5;

// Autopilots keep parameters as float: 9 significant digits round-trip one.
std::string ap_value(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string ap_fixed(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string ap_rotation_text(const PolarSplit& split) {
  return ap_fixed(split.angle_deg, 3) + " deg about (" + ap_fixed(split.axis(0), 4) + ", " +
         ap_fixed(split.axis(1), 4) + ", " + ap_fixed(split.axis(2), 4) + ")";
}

// The symmetric part S, checked: what both autopilots take.
struct ApDeployed {
  PolarSplit split;
  Vec3 b_nT = Vec3::Zero();
  std::vector<std::string> warnings;
};

ApDeployed ap_deployed(const Report& report, const ExportOptions& options, const char* format,
                       const char* orientation_parameter) {
  internal::require_correction(report.fit, format);
  const internal::Correction c = internal::deployed_correction(report.fit.result);
  ApDeployed out;
  out.split = polar_split(c.M);
  out.b_nT = c.b;
  if (orientation_parameter && out.split.angle_deg > options.rotation_warning_deg) {
    out.warnings.push_back("the correction of fit " + std::to_string(report.fit.id) +
                           " includes a rotation of " + ap_rotation_text(out.split) +
                           " (M = R S; the file carries S only, which gives the same " +
                           "total field): the mounting rotation must come from the autopilot's " +
                           orientation_parameter + ", else headings are off by up to " +
                           ap_fixed(out.split.angle_deg, 1) + " deg");
  }
  return out;
}

void ap_refuse(const std::string& format, const std::string& what) {
  throw std::invalid_argument(format + ": " + what);
}

void ap_header_comments(std::ostream& out, const Report& report, const ApDeployed& d,
                        const std::string& prefix) {
  out << prefix << "Magnetometer calibration exported by rig: "
      << c_comment_text(internal::provenance(report)) << ".\n"
      << prefix << c_comment_text(internal::standing_comment(report.fit)) << ".\n"
      << prefix << c_comment_text(drift_statement(report.fit.result)) << ".\n"
      << prefix << "Sensor: " << c_comment_text(report.session.sensor.value_or("unspecified"))
      << ".\n"
      << prefix << "rig's correction is M (Fm - b) with M = R S (polar decomposition); this file "
      << "holds the symmetric S,\n"
      << prefix << "which gives the same corrected total field. R, the mounting rotation: "
      << ap_rotation_text(d.split) << ".\n";
  for (const auto& w : d.warnings) out << prefix << "WARNING: " << c_comment_text(w) << ".\n";
}

}  // namespace

PolarSplit polar_split(const Mat3& M) {
  if (!M.allFinite()) throw std::invalid_argument("the correction matrix M is not finite");
  const double det = M.determinant();
  if (!(det > 0))
    throw std::invalid_argument(
        "the correction matrix M has determinant " + ap_value(det) +
        " <= 0: it mirrors the field (an axis is wired or mapped with the wrong sign), and no "
        "autopilot orientation can represent a reflection; fix the sensor's axis mapping");
  // M = U Sigma V^T = (U V^T)(V Sigma V^T); det M > 0 makes U V^T a proper rotation.
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  PolarSplit out;
  out.rotation = svd.matrixU() * svd.matrixV().transpose();
  out.symmetric = svd.matrixV() * svd.singularValues().asDiagonal() * svd.matrixV().transpose();
  out.symmetric = 0.5 * (out.symmetric + out.symmetric.transpose());  // exactly symmetric
  const Eigen::AngleAxisd angle_axis(out.rotation);
  out.angle_deg = angle_axis.angle() * 180.0 / kApPi;
  out.axis = out.angle_deg > 0 ? angle_axis.axis() : Vec3::UnitZ();
  return out;
}

namespace {

// What the fit's rotation R means on the vehicle. ArduPilot sees Q S (raw - b): rig's corrected
// field without R, turned by the configured orientation Q. The orientation that would carry R
// as well is Q R; said when it is a named rotation other than Q, or when R is beyond the
// warning angle.
void ap_orientation_notes(const ApDeployed& d, int64_t fit_id, const internal::ArdupilotRotation& q,
                          const std::string& parameter, double warning_deg,
                          std::vector<std::string>& warnings, std::string& note) {
  const Mat3 wanted = q.matrix() * d.split.rotation;
  const internal::NearestRotation nearest = internal::nearest_ardupilot_rotation(wanted);
  note = "Q R, the orientation that would also carry R, is " + ap_fixed(nearest.angle_deg, 2) +
         " deg from " + std::string(nearest.rotation.name) + " (" +
         std::to_string(nearest.rotation.number) + ")";
  const bool other_name = nearest.rotation.number != q.number &&
                          internal::angle_between_deg(nearest.rotation.matrix(), q.matrix()) > 1e-6;
  if (nearest.angle_deg <= 1.0 && other_name) {
    warnings.push_back("the fit's rotation R (" + ap_rotation_text(d.split) + ") with " +
                       parameter + " = " + std::string(q.name) + " is within " +
                       ap_fixed(nearest.angle_deg, 2) + " deg of " +
                       std::string(nearest.rotation.name) + ": export with --orientation " +
                       std::string(nearest.rotation.name) +
                       " if the sensor is mounted so, else headings are off by " +
                       ap_fixed(d.split.angle_deg, 1) + " deg");
  } else if (d.split.angle_deg > warning_deg && nearest.angle_deg > 1.0) {
    warnings.push_back(
        "the correction of fit " + std::to_string(fit_id) + " includes a rotation R of " +
        ap_rotation_text(d.split) +
        " (M = R S; the file carries S, which gives the same total field): no named rotation "
        "is within a degree of " +
        parameter + " R (the nearest, " + std::string(nearest.rotation.name) + ", is " +
        ap_fixed(nearest.angle_deg, 1) + " deg away), so the vehicle's headings are off by up to " +
        ap_fixed(d.split.angle_deg, 1) +
        " deg unless the sensor's mounting is corrected or a custom rotation carries it");
  }
}

}  // namespace

ExportText export_ardupilot(const Report& report, const ExportOptions& options) {
  const int instance = options.instance.value_or(1);
  if (instance < 1 || instance > kArdupilotMaxInstance)
    ap_refuse("--instance", "ArduPilot has compasses 1 to 3, got " + std::to_string(instance));
  const std::string orientation_name = options.orientation.value_or("NONE");
  const auto q = internal::ardupilot_rotation(orientation_name);
  if (!q)
    ap_refuse("--orientation", "'" + orientation_name +
                                   "' is not one of ArduPilot's rotations (AP_Math/rotations.h): "
                                   "NONE, YAW_45 .. YAW_315, ROLL_180, ROLL_180_YAW_45, ..., "
                                   "PITCH_270, ..., ROLL_315, or their numbers 0 .. 43");
  const std::string n = instance > 1 ? std::to_string(instance) : "";
  const std::string parameter = "COMPASS_ORIENT" + n;
  ApDeployed d = ap_deployed(report, options, "ardupilot", nullptr);
  std::string rotation_note;
  ap_orientation_notes(d, report.fit.id, *q, parameter, options.rotation_warning_deg, d.warnings,
                       rotation_note);
  // ArduPilot rotates first (rotate_field), then corrects: mag = mat (Q raw + offsets). With
  // offsets = -Q b and mat = Q S Q^T that is Q S (raw - b), rig's correction turned by Q.
  const Mat3 Q = q->matrix();
  const Mat3 mat = Q * d.split.symmetric * Q.transpose();
  const Vec3 offsets_mG = -(Q * d.b_nT) / kApNanoteslaPerMilligauss;
  const Vec3 diagonal(mat(0, 0), mat(1, 1), mat(2, 2));
  const Vec3 off_diagonal(0.5 * (mat(0, 1) + mat(1, 0)), 0.5 * (mat(0, 2) + mat(2, 0)),
                          0.5 * (mat(1, 2) + mat(2, 1)));
  const char axes[3] = {'X', 'Y', 'Z'};
  for (int k = 0; k < 3; ++k) {
    if (!(diagonal(k) > kArdupilotDiagonalMin && diagonal(k) < kArdupilotDiagonalMax))
      ap_refuse("ardupilot",
                std::string("COMPASS_DIA_") + axes[k] + " = " + ap_value(diagonal(k)) +
                    " is outside 0.2 .. 5, which ArduPilot's compass calibration refuses");
    if (!(std::abs(off_diagonal(k)) < kArdupilotOffDiagonalMax))
      ap_refuse("ardupilot",
                std::string("COMPASS_ODI_") + axes[k] + " = " + ap_value(off_diagonal(k)) +
                    " is outside -1 .. 1, which ArduPilot's compass calibration refuses");
  }
  if (!(offsets_mG.norm() < kArdupilotOffsetsMax_mG))
    ap_refuse("ardupilot",
              "the offsets' length " + ap_fixed(offsets_mG.norm(), 1) +
                  " mG exceeds COMPASS_OFFS_MAX's default of 1800 mG: ArduPilot refuses to arm "
                  "(\"Compass offsets too high\"); move the sensor away from the iron");
  std::ostringstream out;
  ap_header_comments(out, report, d, "# ");
  out << "# ArduPilot rotates the raw field (AP_Compass_Backend::rotate_field: the driver's own "
         "rotation,\n"
      << "# then " << parameter
      << " for an external compass, AHRS_ORIENTATION for an internal "
         "one) and then\n"
      << "# applies mag = mat * (raw + offsets), raw in milligauss (correct_field), with\n"
      << "# mat = [[DIA_X, ODI_X, ODI_Y], [ODI_X, DIA_Y, ODI_Z], [ODI_Y, ODI_Z, DIA_Z]].\n"
      << "# These values are for orientation " << q->name << " (" << q->number
      << "): offsets = -Q b, mat = Q S Q^T, so the vehicle\n"
      << "# sees Q S (raw - b). For an internal compass " << parameter
      << " is not applied: export with --orientation\n"
      << "# set to the vehicle's AHRS_ORIENTATION. The driver's own rotation must be none, as for "
         "rig's readings.\n"
      << "# " << c_comment_text(rotation_note) << ".\n"
      << "# Compass " << instance << ". COMPASS_SCALE" << n << " = 0: no further scale factor.\n";
  for (int k = 0; k < 3; ++k)
    out << "COMPASS_OFS" << n << '_' << axes[k] << ',' << ap_value(offsets_mG(k)) << '\n';
  for (int k = 0; k < 3; ++k)
    out << "COMPASS_DIA" << n << '_' << axes[k] << ',' << ap_value(diagonal(k)) << '\n';
  for (int k = 0; k < 3; ++k)
    out << "COMPASS_ODI" << n << '_' << axes[k] << ',' << ap_value(off_diagonal(k)) << '\n';
  out << "COMPASS_SCALE" << n << ",0\n";
  out << parameter << ',' << q->number << '\n';
  return {out.str(), d.warnings};
}

ExportText export_px4(const Report& report, const ExportOptions& options, const RawReadings& raw) {
  const int instance = options.instance.value_or(0);
  if (instance < 0 || instance > kPx4MaxInstance)
    ap_refuse("--instance",
              "PX4 has magnetometer calibrations 0 to 3 (CAL_MAG0 .. CAL_MAG3), got " +
                  std::to_string(instance));
  const int vehicle = options.vehicle_id.value_or(1);
  if (vehicle < 1 || vehicle > 255)
    ap_refuse("--vehicle-id", "a MAVLink system id is 1 .. 255, got " + std::to_string(vehicle));
  const std::string p = "CAL_MAG" + std::to_string(instance) + "_";
  const ApDeployed d = ap_deployed(report, options, "px4", (p + "ROT").c_str());
  const Mat3& S = d.split.symmetric;
  // scale (raw - offset) = S (Fm - b): offset = b, in gauss.
  const Vec3 offsets_G = d.b_nT / kApNanoteslaPerGauss;
  const Vec3 scale(S(0, 0), S(1, 1), S(2, 2));
  const Vec3 off_diagonal(S(0, 1), S(0, 2), S(1, 2));
  const char axes[3] = {'X', 'Y', 'Z'};
  for (int k = 0; k < 3; ++k) {
    if (!(scale(k) >= kPx4ScaleMin && scale(k) <= kPx4ScaleMax))
      ap_refuse("px4", p + axes[k] + "SCALE = " + ap_value(scale(k)) +
                           " is outside 0.1 .. 3.0, the parameter's range in PX4");
  }
  if (!offsets_G.allFinite() || !off_diagonal.allFinite())
    ap_refuse("px4", "offsets are not finite");
  ApDeployed checked = d;
  const std::vector<std::string> kept_defaults = internal::px4_kept_defaults(
      report, raw, p, {offsets_G, scale, off_diagonal}, d.split.symmetric);
  for (const auto& w : kept_defaults) checked.warnings.push_back(w);
  std::ostringstream out;
  out << "# Onboard parameters for Vehicle " << vehicle << "\n#\n";
  ap_header_comments(out, report, checked, "# ");
  out << "# PX4 applies scale * (raw - offset), raw in gauss "
         "(sensor_calibration/Magnetometer.hpp);\n"
      << "# scale is symmetric with xSCALE on the diagonal and xODIAG = (xy, xz, yz); offset = b.\n"
      << "# " << p << "ID (the device id) is left as the vehicle has it: PX4 uses the calibration\n"
      << "# only for the magnetometer with that id.\n#\n"
      << "# " << p
      << "ROT is applied after the correction (Correct(): rotation * (scale * (raw "
         "- offset))),\n"
      << "# so the values hold for any rotation. PX4 takes a group of values only where it "
         "differs from\n"
      << "# the current one by more than a threshold: reboot after loading, so that the "
         "comparison is\n"
      << "# with the defaults (Reset()).\n"
      << "# QGroundControl loads this file only into the vehicle with system id " << vehicle
      << " (--vehicle-id).\n#\n"
      << "# Vehicle-Id Component-Id Name Value Type\n";
  // Type 9: MAV_PARAM_TYPE_REAL32.
  const auto row = [&](const std::string& name, double value) {
    out << vehicle << "\t1\t" << name << '\t' << ap_value(value) << "\t9\n";
  };
  for (int k = 0; k < 3; ++k) row(p + axes[k] + "OFF", offsets_G(k));
  for (int k = 0; k < 3; ++k) row(p + axes[k] + "SCALE", scale(k));
  for (int k = 0; k < 3; ++k) row(p + axes[k] + "ODIAG", off_diagonal(k));
  if (const auto& thermal = report.fit.result.thermal) {  // issue 31: export/thermal_export.h
    const auto typed = [&](const std::string& name, double value, int type) {
      out << vehicle << "\t1\t" << name << '\t' << ap_value(value) << '\t' << type << '\n';
    };
    internal::px4_thermal_rows(*thermal, instance, typed, checked.warnings);
  }
  return {out.str(), checked.warnings};
}

}  // namespace rig::app
