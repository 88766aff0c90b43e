#include "rig/procedures/plane_scan.h"

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace rig::procedures {

namespace {

constexpr double kFullTurn_deg = 360.0;
// Labels carry at most this many decimals; a step that needs more is written rounded.
constexpr int kMaxDecimals = 6;
// A turning axis counts as along +-e_k within this (the tilts are exact quarter turns, so
// only rounding separates them).
constexpr double kAlignTolerance = 1e-6;

bool is_scan_axis(char axis) { return axis == 'x' || axis == 'y' || axis == 'z'; }

Eigen::Vector3d unit(char axis) {
  return axis == 'x'   ? Eigen::Vector3d::UnitX()
         : axis == 'y' ? Eigen::Vector3d::UnitY()
                       : Eigen::Vector3d::UnitZ();
}

// Decimals needed to write every multiple of the step exactly: 0 for whole steps.
int decimals_for(double step_deg) {
  double scale = 1.0;
  for (int d = 0; d < kMaxDecimals; ++d, scale *= 10.0) {
    const double scaled = step_deg * scale;
    if (std::abs(scaled - std::round(scaled)) < 1e-9 * std::max(1.0, scaled)) return d;
  }
  return kMaxDecimals;
}

bool all_digits(std::string_view text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "030", "007.5": exactly three whole digits, then optionally '.' and 1..kMaxDecimals digits.
std::optional<double> parse_angle(std::string_view text) {
  const std::string_view whole = text.substr(0, 3);
  const std::string_view rest = text.substr(whole.size());
  if (whole.size() != 3 || !all_digits(whole)) return std::nullopt;
  double value = (whole[0] - '0') * 100.0 + (whole[1] - '0') * 10.0 + (whole[2] - '0');
  if (!rest.empty()) {
    const std::string_view decimals = rest.substr(1);
    if (rest[0] != '.' || decimals.size() > kMaxDecimals || !all_digits(decimals))
      return std::nullopt;
    double fraction = 0.0, scale = 1.0;
    for (char c : decimals) {
      fraction = fraction * 10.0 + (c - '0');
      scale *= 10.0;
    }
    value += fraction / scale;  // one rounding: 25 / 100, not 0.2 + 0.05
  }
  if (value > kFullTurn_deg) return std::nullopt;
  return value;
}

// A table axis that can go through the whole 0..360 of a scan.
bool turns_fully(const drivers::AxisLimits& limits) {
  return limits.continuous || (limits.min_deg <= 0.0 && limits.max_deg >= kFullTurn_deg);
}

// The sensor-frame axis about which turning `table_axis` from `tilt` turns the sensor. Turning
// an axis conjugates by the axes inside it only, so the sensor-frame axis stays fixed during
// the scan; R(tilt)^T R(tilt + 90 on that axis) is a quarter turn about it, whose skew part
// (q - q^T) / 2 is sin(90) [u]x.
Eigen::Vector3d turning_axis(const drivers::KinematicChain& chain, drivers::Attitude tilt,
                             std::size_t table_axis) {
  const Eigen::Matrix3d r0 = drivers::attitude_rotation(chain, tilt);
  tilt[table_axis] += 90.0;
  const Eigen::Matrix3d q = r0.transpose() * drivers::attitude_rotation(chain, tilt);
  return Eigen::Vector3d(q(2, 1) - q(1, 2), q(0, 2) - q(2, 0), q(1, 0) - q(0, 1)) / 2.0;
}

// Every way the rig can turn one of its full-turn axes, best first: the axes inside the turning
// one at 0, +90 or -90 (within their limits), the axes outside it at 0; the smallest total tilt
// first, then the fewest negative angles, then the outermost turning axis. So every direct
// scan (no tilt) comes before any tipped one.
std::vector<ScanMotion> candidate_motions(const drivers::RigProfile& profile) {
  constexpr double kTilts[] = {0.0, 90.0, -90.0};
  const auto& limits = profile.turntable.limits;
  struct Ranked {
    double tilt_deg;
    int negatives;
    ScanMotion motion;
  };
  std::vector<Ranked> ranked;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!turns_fully(limits[axis])) continue;
    for (double middle : kTilts) {
      for (double inner : kTilts) {
        const drivers::Attitude tilt{0.0, axis < 1 ? middle : 0.0, axis < 2 ? inner : 0.0};
        if ((axis >= 1 && middle != 0.0) || (axis >= 2 && inner != 0.0)) continue;  // repeats
        if (!limits[1].allows(tilt.gamma_deg) || !limits[2].allows(tilt.theta_deg)) continue;
        ranked.push_back({std::abs(middle) + std::abs(inner), (middle < 0) + (inner < 0),
                          ScanMotion{axis, tilt, 1}});
      }
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.tilt_deg != b.tilt_deg) return a.tilt_deg < b.tilt_deg;
    if (a.negatives != b.negatives) return a.negatives < b.negatives;
    return a.motion.table_axis < b.motion.table_axis;
  });
  std::vector<ScanMotion> out;
  for (const Ranked& r : ranked) out.push_back(r.motion);
  return out;
}

std::string limits_text(const drivers::AxisLimits& limits) {
  if (limits.continuous) return "continuous";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g .. %g", limits.min_deg, limits.max_deg);
  return buffer;
}

// Why no motion turns sensor axis `axis` fully, in the rig's words.
std::string no_motion_reason(char axis, const drivers::RigProfile& profile) {
  std::string full, all;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = std::string(drivers::kAxisNames[k]) + " (" +
                             drivers::to_string(profile.kinematics.links[k]) + ")";
    all += (all.empty() ? "" : ", ") + name + " " + limits_text(profile.turntable.limits[k]);
    if (turns_fully(profile.turntable.limits[k])) full += (full.empty() ? "" : ", ") + name;
  }
  if (full.empty()) {
    return "none of its axes turns through 0 .. 360 (" + all +
           "); a scan needs a continuous axis or limits that include 0 .. 360";
  }
  return "of its axes only " + full + " turns through 0 .. 360, and no tilt of the axes inside " +
         "it to 0 or +-90 degrees within their limits brings it onto sensor " + axis + " (" + all +
         ")";
}

void append_pass(const ScanMotion& motion, const PlaneScanGenerator& generator, char axis,
                 bool backward, std::vector<PlannedAttitude>& out) {
  const int steps = static_cast<int>(std::lround(kFullTurn_deg / generator.step_deg));
  for (int n = 0; n <= steps; ++n) {
    const int k = backward ? steps - 1 - n : n;
    if (k < 0) break;  // the return pass has one point fewer: it starts a step below 360
    // Counted, not accumulated, so that the forward pass ends on 360 exactly.
    const double angle_deg = kFullTurn_deg * k / steps;
    drivers::Attitude attitude = motion.tilt;
    attitude[motion.table_axis] = angle_deg;
    out.push_back({scan_label(axis, angle_deg, backward, generator.step_deg), generator.set,
                   attitude, generator.line});
  }
}

}  // namespace

int PlaneScanGenerator::points_per_axis() const noexcept {
  const int steps = static_cast<int>(std::lround(kFullTurn_deg / step_deg));
  return steps + 1 + (backward ? steps : 0);
}

std::optional<ScanPoint> parse_scan_label(std::string_view label) {
  constexpr std::string_view kPrefix = "scan-";
  if (!label.starts_with(kPrefix)) return std::nullopt;
  label.remove_prefix(kPrefix.size());
  // "<axis>-<f|b><angle>"
  if (label.size() < 6 || !is_scan_axis(label[0]) || label[1] != '-' ||
      (label[2] != 'f' && label[2] != 'b'))
    return std::nullopt;
  const auto angle = parse_angle(label.substr(3));
  if (!angle) return std::nullopt;
  return ScanPoint{label[0], *angle, label[2] == 'b'};
}

std::string scan_label(char axis, double angle_deg, bool backward, double step_deg) {
  assert(is_scan_axis(axis));
  const int decimals = decimals_for(step_deg);
  char number[32];
  // Zero-padded to three whole digits, so that the labels of a scan sort by angle.
  std::snprintf(number, sizeof number, "%0*.*f", decimals > 0 ? 4 + decimals : 3, decimals,
                angle_deg);
  return std::string("scan-") + axis + '-' + (backward ? 'b' : 'f') + number;
}

std::optional<ScanMotion> scan_motion(char axis, const drivers::RigProfile& profile,
                                      std::string* why) {
  assert(is_scan_axis(axis));
  const Eigen::Vector3d target = unit(axis);
  for (ScanMotion motion : candidate_motions(profile)) {
    const Eigen::Vector3d u = turning_axis(profile.kinematics, motion.tilt, motion.table_axis);
    if ((u - target).norm() < kAlignTolerance) return motion;
    if ((u + target).norm() < kAlignTolerance) {
      motion.sense = -1;
      return motion;
    }
  }
  if (why) *why = no_motion_reason(axis, profile);
  return std::nullopt;
}

std::vector<PlannedAttitude> plane_scan_attitudes(const PlaneScanGenerator& generator,
                                                  const drivers::RigProfile& profile,
                                                  const std::string& file) {
  std::vector<PlannedAttitude> out;
  std::vector<Diagnostic> problems;
  for (char axis : generator.axes) {
    std::string why;
    const auto motion = scan_motion(axis, profile, &why);
    if (!motion) {
      problems.push_back({file, generator.line,
                          std::string("plane scan: sensor axis ") + axis +
                              " cannot be turned through 360 degrees on rig '" + profile.name +
                              "': " + why});
      continue;
    }
    append_pass(*motion, generator, axis, false, out);
    if (generator.backward) append_pass(*motion, generator, axis, true, out);
  }
  if (!problems.empty()) throw ProcedureError(std::move(problems));
  return out;
}

}  // namespace rig::procedures
