// Plane-scan fit of the non-orthogonality matrix C; the maths is in orthogonality.h.
#include "rig/solver/orthogonality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "angles.h"

namespace rig::solver {
namespace {

using internal::kDeg;
using internal::kRad;
// Angles closer than this count as the same angle (encoder noise, 0 vs 360).
constexpr double kSameAngleDeg = kHysteresisAngleTolDeg;
// A channel's amplitude below this fraction of the largest one means the field is within about
// half a degree of the rotation axis: its phase is then meaningless, not just noisy.
constexpr double kMinRelativeAmplitude = 0.01;
// Amplitude below this many of its standard errors: phase error above about 6 degrees.
constexpr double kMinAmplitudeSnr = 10.0;
// Warn above these; refuse above kMaxDepartureDeg (the channels' axis mapping is wrong).
constexpr double kWarnGapDeg = 90.0;
constexpr double kWarnDepartureDeg = 5.0;
constexpr double kMaxDepartureDeg = 30.0;

double wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  return w;
}

// Wrapped to (-180, 180].
double wrap180(double deg) {
  double w = wrap360(deg);
  if (w > 180.0) w -= 360.0;
  return w;
}

double circular_distance(double a_deg, double b_deg) { return std::abs(wrap180(a_deg - b_deg)); }

int axis_index(char axis) {
  switch (axis) {
    case 'x':
      return 0;
    case 'y':
      return 1;
    case 'z':
      return 2;
    default:
      return -1;
  }
}

std::string scan_name(char axis) { return std::string("scan about ") + axis; }

// Distinct angles (mod 360, merged within kSameAngleDeg) and the largest circular gap.
void angle_coverage(const PlaneScan& scan, int* distinct, double* largest_gap) {
  std::vector<double> angles;
  for (const ScanSample& s : scan.samples) angles.push_back(wrap360(s.angle_deg));
  std::sort(angles.begin(), angles.end());
  std::vector<double> unique;
  for (double a : angles) {
    if (unique.empty() || a - unique.back() > kSameAngleDeg) unique.push_back(a);
  }
  if (unique.size() > 1 && unique.front() + 360.0 - unique.back() <= kSameAngleDeg) {
    unique.pop_back();  // 359.999.. and 0 are one angle
  }
  *distinct = static_cast<int>(unique.size());
  double gap = 360.0;
  if (unique.size() > 1) {
    gap = unique.front() + 360.0 - unique.back();
    for (std::size_t i = 1; i < unique.size(); ++i) gap = std::max(gap, unique[i] - unique[i - 1]);
  }
  *largest_gap = gap;
}

}  // namespace

SinusoidFit fit_sinusoid(const std::vector<double>& angles_deg,
                         const std::vector<double>& values_nT) {
  if (angles_deg.size() != values_nT.size()) {
    throw DataError("fit_sinusoid: " + std::to_string(angles_deg.size()) + " angles but " +
                    std::to_string(values_nT.size()) + " values");
  }
  const auto n = static_cast<Eigen::Index>(angles_deg.size());
  if (n < 4) {
    throw DataError("fit_sinusoid: " + std::to_string(n) +
                    " samples; a0 + a cos + b sin needs at least 4 to estimate its error");
  }
  Eigen::MatrixXd x(n, 3);
  Eigen::VectorXd y(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const double phi = angles_deg[static_cast<std::size_t>(r)] * kRad;
    x(r, 0) = 1.0;
    x(r, 1) = std::cos(phi);
    x(r, 2) = std::sin(phi);
    y(r) = values_nT[static_cast<std::size_t>(r)];
  }
  // QR rather than normal equations: the columns are far from orthogonal on a partial circle.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::Vector3d beta = qr.solve(y);
  const double rss = (x * beta - y).squaredNorm();
  const Eigen::Matrix3d r_factor =
      qr.matrixQR().topLeftCorner<3, 3>().triangularView<Eigen::Upper>();
  // (X^T X)^-1 = R^-1 R^-T.
  const Eigen::Matrix3d r_inv = r_factor.inverse();
  const Eigen::Matrix3d cov = rss / static_cast<double>(n - 3) * r_inv * r_inv.transpose();

  SinusoidFit fit;
  fit.n = static_cast<int>(n);
  fit.offset_nT = beta(0);
  const double a = beta(1);
  const double b = beta(2);
  fit.amplitude_nT = std::hypot(a, b);
  fit.phase_deg = wrap180(std::atan2(b, a) * kDeg);
  fit.rms_residual_nT = std::sqrt(rss / static_cast<double>(n));
  if (fit.amplitude_nT > 0) {
    // First-order propagation: dA = (a da + b db) / A, dtheta = (a db - b da) / A^2.
    const double amp = fit.amplitude_nT;
    const Eigen::Vector2d j_amp(a / amp, b / amp);
    const Eigen::Vector2d j_phase(-b / (amp * amp), a / (amp * amp));
    const Eigen::Matrix2d c2 = cov.bottomRightCorner<2, 2>();
    fit.amplitude_std_error_nT = std::sqrt(std::max(0.0, j_amp.dot(c2 * j_amp)));
    fit.phase_std_error_deg = std::sqrt(std::max(0.0, j_phase.dot(c2 * j_phase))) * kDeg;
  }
  return fit;
}

Hysteresis scan_hysteresis(const PlaneScan& scan) {
  std::vector<const ScanSample*> forward;
  for (const ScanSample& s : scan.samples) {
    if (!s.backward) forward.push_back(&s);
  }
  Hysteresis h;
  Eigen::Array3d sum_sq = Eigen::Array3d::Zero();
  for (const ScanSample& back : scan.samples) {
    if (!back.backward) continue;
    const ScanSample* best = nullptr;
    double best_distance = kHysteresisAngleTolDeg;
    for (const ScanSample* f : forward) {
      const double d = circular_distance(f->angle_deg, back.angle_deg);
      if (d <= best_distance) {
        best_distance = d;
        best = f;
      }
    }
    if (best == nullptr) continue;
    const Eigen::Array3d diff = (back.measured_nT - best->measured_nT).array().abs();
    h.max_abs_nT = h.max_abs_nT.array().max(diff).matrix();
    sum_sq += diff.square();
    ++h.pairs;
  }
  if (h.pairs > 0) {
    h.rms_nT = (sum_sq / h.pairs).sqrt().matrix();
    h.max_abs_all_nT = h.max_abs_nT.maxCoeff();
    h.rms_all_nT = std::sqrt(sum_sq.sum() / (3.0 * h.pairs));
  }
  return h;
}

OrthogonalityResult fit_orthogonality(const std::vector<PlaneScan>& scans) {
  // One scan per axis, in x, y, z order.
  std::array<const PlaneScan*, 3> by_axis{nullptr, nullptr, nullptr};
  for (const PlaneScan& scan : scans) {
    const int k = axis_index(scan.rotation_axis);
    if (k < 0) {
      throw DataError(std::string("plane scan with rotation axis '") + scan.rotation_axis +
                      "': must be 'x', 'y' or 'z'");
    }
    if (by_axis[static_cast<std::size_t>(k)] != nullptr) {
      throw DataError("two " + scan_name(scan.rotation_axis) +
                      "; give one scan per axis (join the passes into one scan)");
    }
    by_axis[static_cast<std::size_t>(k)] = &scan;
  }
  for (int k = 0; k < 3; ++k) {
    if (by_axis[static_cast<std::size_t>(k)] == nullptr) {
      throw DataError("no " + scan_name("xyz"[k]) +
                      ": C needs a plane scan about each of x, y and z (eqs. 1-3)");
    }
  }

  OrthogonalityResult result;
  for (int k = 0; k < 3; ++k) {
    const PlaneScan& scan = *by_axis[static_cast<std::size_t>(k)];
    ScanFit sf;
    sf.rotation_axis = scan.rotation_axis;
    angle_coverage(scan, &sf.distinct_angles, &sf.largest_gap_deg);
    if (sf.distinct_angles < kMinDistinctAngles) {
      throw DataError(scan_name(scan.rotation_axis) + " has " + std::to_string(sf.distinct_angles) +
                      " distinct angles; at least " + std::to_string(kMinDistinctAngles) +
                      " are needed to fit its sinusoids");
    }
    if (sf.largest_gap_deg > kMaxAngleGapDeg) {
      throw DataError(scan_name(scan.rotation_axis) + " leaves a gap of " +
                      std::to_string(sf.largest_gap_deg) + " degrees; the angles must cover " +
                      "more than half the circle (gap at most " + std::to_string(kMaxAngleGapDeg) +
                      ")");
    }
    if (sf.largest_gap_deg > kWarnGapDeg) {
      result.warnings.push_back(scan_name(scan.rotation_axis) + " leaves a gap of " +
                                std::to_string(sf.largest_gap_deg) +
                                " degrees; phases are poorly determined");
    }
    std::vector<double> angles;
    for (const ScanSample& s : scan.samples) angles.push_back(s.angle_deg);
    for (int c = 0; c < 3; ++c) {
      std::vector<double> values;
      for (const ScanSample& s : scan.samples) values.push_back(s.measured_nT(c));
      sf.channels[static_cast<std::size_t>(c)] = fit_sinusoid(angles, values);
    }
    sf.hysteresis = scan_hysteresis(scan);
    if (sf.hysteresis.pairs == 0) {
      result.warnings.push_back(scan_name(scan.rotation_axis) +
                                " has no backward pass at the forward angles: hysteresis not "
                                "measured");
    }
    result.scans.push_back(sf);
  }

  double max_amplitude = 0;
  for (const ScanFit& sf : result.scans) {
    for (const SinusoidFit& f : sf.channels)
      max_amplitude = std::max(max_amplitude, f.amplitude_nT);
  }

  // d_k = 90 - |theta_i - theta_j| in the scan about k, channels i < j the other two.
  Vec3 departure = Vec3::Zero();
  Vec3 departure_var = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const ScanFit& sf = result.scans[static_cast<std::size_t>(k)];
    const int i = k == 0 ? 1 : 0;
    const int j = k == 2 ? 1 : 2;
    for (int c : {i, j}) {
      const SinusoidFit& f = sf.channels[static_cast<std::size_t>(c)];
      if (f.amplitude_nT < kMinRelativeAmplitude * max_amplitude ||
          f.amplitude_nT < kMinAmplitudeSnr * f.amplitude_std_error_nT) {
        throw DataError(scan_name(sf.rotation_axis) + ": channel " + "xyz"[c] + " has amplitude " +
                        std::to_string(f.amplitude_nT) +
                        " nT, too small for a phase; the field must not lie near the rotation "
                        "axis (turn the sensor so it has a component across the scan plane)");
      }
    }
    const SinusoidFit& fi = sf.channels[static_cast<std::size_t>(i)];
    const SinusoidFit& fj = sf.channels[static_cast<std::size_t>(j)];
    const double d = 90.0 - std::abs(wrap180(fi.phase_deg - fj.phase_deg));
    if (std::abs(d) > kMaxDepartureDeg) {
      throw DataError(scan_name(sf.rotation_axis) + ": channels " + "xyz"[i] + " and " + "xyz"[j] +
                      " differ in phase by " + std::to_string(90.0 - d) +
                      " degrees, not about 90; check the channels' axis mapping");
    }
    if (std::abs(d) > kWarnDepartureDeg) {
      result.warnings.push_back(scan_name(sf.rotation_axis) + ": channels " + "xyz"[i] + " and " +
                                "xyz"[j] + " are " + std::to_string(d) +
                                " degrees from orthogonal; small-angle readings of C may not "
                                "apply downstream");
    }
    departure(k) = d;
    departure_var(k) = fi.phase_std_error_deg * fi.phase_std_error_deg +
                       fj.phase_std_error_deg * fj.phase_std_error_deg;
  }

  // Exact inversion of the convention (header): a = d_z; (b, c) from (d_y, d_x).
  const auto lean = [](double dx_deg, double dy_deg) {
    const double tx = std::tan(dx_deg * kRad);
    const double ty = std::tan(dy_deg * kRad);
    const double n = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
    return Eigen::Vector2d(std::asin(n * ty) * kDeg, std::asin(n * tx) * kDeg);  // (b, c)
  };
  const Eigen::Vector2d bc = lean(departure(0), departure(1));
  // Jacobian of (b, c) w.r.t. (d_x, d_y) by central differences; the map is smooth and near
  // the identity, so a 1e-4 degree step is ample.
  constexpr double kStep = 1e-4;
  Eigen::Matrix2d jac;
  jac.col(0) =
      (lean(departure(0) + kStep, departure(1)) - lean(departure(0) - kStep, departure(1))) /
      (2 * kStep);
  jac.col(1) =
      (lean(departure(0), departure(1) + kStep) - lean(departure(0), departure(1) - kStep)) /
      (2 * kStep);
  const Eigen::Matrix2d bc_cov =
      jac * Eigen::Vector2d(departure_var(0), departure_var(1)).asDiagonal() * jac.transpose();

  result.angles_deg = Vec3(departure(2), bc(0), bc(1));
  result.angle_std_error_deg =
      Vec3(std::sqrt(departure_var(2)), std::sqrt(bc_cov(0, 0)), std::sqrt(bc_cov(1, 1)));

  // Same formula as rig::drivers::non_orthogonality_from_angles (see the header).
  const double sa = std::sin(result.angles_deg(0) * kRad);
  const double sb = std::sin(result.angles_deg(1) * kRad);
  const double sc = std::sin(result.angles_deg(2) * kRad);
  result.C << 1.0, 0.0, 0.0,              //
      sa, std::sqrt(1.0 - sa * sa), 0.0,  //
      sb, sc, std::sqrt(1.0 - sb * sb - sc * sc);
  const auto between = [&](int p, int q) {
    return std::acos(std::clamp(result.C.row(p).dot(result.C.row(q)), -1.0, 1.0)) * kDeg;
  };
  result.axis_angles_deg = Vec3(between(0, 1), between(0, 2), between(1, 2));
  return result;
}

}  // namespace rig::solver
