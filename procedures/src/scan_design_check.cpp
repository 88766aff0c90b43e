// Model orthogonality: does the fit set hold a plane scan the solver can fit about every sensor
// axis (solver/include/rig/solver/orthogonality.h, fit_orthogonality())? Scan points are found
// by their labels (plane_scan.h), so written attitudes labelled like them count too.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "design_check.h"
#include "rig/procedures/plane_scan.h"
#include "rig/solver/orthogonality.h"

namespace rig::procedures::internal {

namespace {

// The channels' phases need the field across the scan plane: nearer the scan axis than this,
// their amplitudes shrink towards the noise (the solver's "too small for a phase").
constexpr double kFieldNearScanAxis_deg = 10.0;
// Angles closer than this are the same point (0 and 360 are too).
constexpr double kSameAngle_deg = 1e-6;
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct ScanAngles {
  std::vector<double> angles_deg;  // of the fit-set points, in [0, 360)
  const PlannedAttitude* first = nullptr;
};

std::vector<double> distinct_angles(std::vector<double> angles_deg) {
  std::sort(angles_deg.begin(), angles_deg.end());
  angles_deg.erase(std::unique(angles_deg.begin(), angles_deg.end(),
                               [](double a, double b) { return b - a < kSameAngle_deg; }),
                   angles_deg.end());
  if (angles_deg.size() > 1 && angles_deg.back() > 360.0 - kSameAngle_deg) angles_deg.pop_back();
  return angles_deg;
}

// The largest step between neighbouring angles round the circle; `sorted` is not empty.
double largest_gap_deg(const std::vector<double>& sorted) {
  double gap = 360.0 - sorted.back() + sorted.front();
  for (std::size_t k = 1; k < sorted.size(); ++k) gap = std::max(gap, sorted[k] - sorted[k - 1]);
  return gap;
}

// fit_sinusoid()'s design: rows [1 cos(phi) sin(phi)] (paper eqs. 1-3).
double sinusoid_condition(const std::vector<double>& angles_deg) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(angles_deg.size()), 3);
  for (std::size_t k = 0; k < angles_deg.size(); ++k) {
    const double phi = angles_deg[k] * kDegToRad;
    design.row(static_cast<Eigen::Index>(k)) << 1.0, std::cos(phi), std::sin(phi);
  }
  return normalised_condition(design);
}

// Angle between the lab field and the scan axis: the scan turns the sensor about its axis k,
// which stays where the scan's first attitude puts it in the table frame (R e_k).
double field_to_scan_axis_deg(const PlannedAttitude& first, char axis,
                              const drivers::RigProfile& profile, const Eigen::Vector3d& lab) {
  const Eigen::Matrix3d r = drivers::attitude_rotation(profile.kinematics, first.attitude);
  const Eigen::Vector3d along = r.col(axis - 'x');
  return std::acos(std::min(1.0, std::abs(along.dot(lab.normalized())))) / kDegToRad;
}

std::string axis_list(const std::string& axes) {
  std::string out;
  for (char axis : axes) out += (out.empty() ? "" : ", ") + std::string(1, axis);
  return out;
}

}  // namespace

DesignCheck check_scan_design(const Procedure& procedure,
                              const std::vector<PlannedAttitude>& attitudes,
                              const drivers::RigProfile& profile, Problems& errors,
                              Problems& warnings) {
  DesignCheck check;
  const std::vector<Eigen::Matrix3d> rotations = fit_rotations(attitudes, profile, check);
  std::map<char, ScanAngles> scans;
  for (const PlannedAttitude& a : attitudes) {
    if (a.set == solver::ReadingSet::kTest) continue;
    const auto point = parse_scan_label(a.label);
    if (!point) continue;
    ScanAngles& scan = scans[point->axis];
    if (!scan.first) scan.first = &a;
    scan.angles_deg.push_back(std::fmod(point->angle_deg, 360.0));
  }
  check.distinct_fit = count_distinct(rotations);
  check.required_fit = 3 * solver::kMinDistinctAngles;  // per scan, for x, y and z
  const int line = procedure.fit_model_line();

  std::string missing;
  for (char axis : std::string("xyz")) {
    if (!scans.contains(axis)) {
      missing += axis;
      continue;
    }
    const std::vector<double> angles = distinct_angles(scans[axis].angles_deg);
    const std::string scan = std::string("the plane scan about ") + axis;
    if (static_cast<int>(angles.size()) < solver::kMinDistinctAngles) {
      errors.add(line, "the orthogonality model needs at least " +
                           std::to_string(solver::kMinDistinctAngles) +
                           " distinct angles in each plane scan; " + scan + " has " +
                           std::to_string(angles.size()) +
                           " in the fit set (a step of at most 45 degrees gives 8)");
      continue;
    }
    if (const double gap = largest_gap_deg(angles); gap > solver::kMaxAngleGapDeg) {
      errors.add(line, scan + " leaves " + std::to_string(static_cast<int>(std::lround(gap))) +
                           " degrees between neighbouring angles of the fit set (at most 180)");
      continue;
    }
    check.condition_number = std::max(check.condition_number, sinusoid_condition(angles));
    const PlannedAttitude& first = *scans[axis].first;
    const double near_deg =
        field_to_scan_axis_deg(first, axis, profile, procedure.lab_field.direction());
    if (near_deg < kFieldNearScanAxis_deg) {
      warnings.add(first.line, scan + " turns the sensor about a direction only " +
                                   std::to_string(static_cast<int>(std::lround(near_deg))) +
                                   " degrees from the lab field ([lab_field]): the channels' "
                                   "sinusoids will be small for their phases");
    }
  }
  if (!missing.empty()) {
    errors.add(line,
               "the orthogonality model needs a plane scan about each sensor axis (x, y "
               "and z) in the fit set; there is none about " +
                   axis_list(missing) +
                   ": add [[generate]] kind = \"plane-scan\" (axes x, y, z by default)");
  }
  return check;
}

}  // namespace rig::procedures::internal
