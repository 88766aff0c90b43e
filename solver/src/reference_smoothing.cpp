// The reference's track smoothed (drift.h): a random walk (the drift) seen through white noise
// (the reference's own), per axis, smoothed by the Rauch-Tung-Striebel smoother of the local
// level model (Durbin and Koopman, "Time Series Analysis by State Space Methods", ch. 2):
//   x(k) = x(k-1) + w,  w ~ N(0, q dt);   y(k) = x(k) + v,  v ~ N(0, r).
// q and r come from the track itself: a difference of the readings L samples apart has variance
// q L dt + 2 r, so a line through the variances of several lags gives q (slope) and 2 r
// (intercept). On a still day q is near 0 and the smoother averages the whole run, so the
// reference's own noise leaves the correction; on a drifting one it follows the drift.
#include <algorithm>
#include <array>
#include <cmath>

#include "rig/solver/drift.h"

namespace rig::solver {

namespace {

// A robust variance of zero-mean Gaussian values: median(x^2) = 0.4549 sigma^2. A step (a lift)
// spoils a few differences; the median does not follow them.
double robust_variance(std::vector<double> squares) {
  if (squares.empty()) return 0.0;
  auto mid = squares.begin() + static_cast<std::ptrdiff_t>(squares.size() / 2);
  std::nth_element(squares.begin(), mid, squares.end());
  return *mid / 0.4549;
}

// The segments of the track with a field, none longer apart than max_gap_s: [first, last].
std::vector<std::pair<std::size_t, std::size_t>> segments(const ReferenceTrack& track) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  bool open = false;
  for (std::size_t i = 0; i < track.t_s.size(); ++i) {
    if (!track.field_nT[i]) {
      open = false;
      continue;
    }
    if (open && track.t_s[i] - track.t_s[out.back().second] <= track.max_gap_s) {
      out.back().second = i;
    } else {
      out.push_back({i, i});
      open = true;
    }
  }
  return out;
}

struct Variances {
  double walk = 0.0;   // q, nT^2 per second
  double noise = 0.0;  // r, nT^2
};

// q and r by weighted least squares through (L dt, var(lag L)), every axis pooled.
Variances estimate_variances(const ReferenceTrack& track,
                             const std::vector<std::pair<std::size_t, std::size_t>>& parts) {
  constexpr std::array<std::size_t, 6> kLags{1, 2, 4, 8, 16, 32};
  std::vector<double> x, v;
  for (const std::size_t lag : kLags) {
    std::vector<double> squares, spans;
    for (const auto& [first, last] : parts) {
      for (std::size_t i = first; i + lag <= last; ++i) {
        const Vec3 d = *track.field_nT[i + lag] - *track.field_nT[i];
        for (int k = 0; k < 3; ++k) squares.push_back(d(k) * d(k));
        spans.push_back(track.t_s[i + lag] - track.t_s[i]);
      }
    }
    if (spans.size() < 8) break;
    auto mid = spans.begin() + static_cast<std::ptrdiff_t>(spans.size() / 2);
    std::nth_element(spans.begin(), mid, spans.end());
    x.push_back(*mid);
    v.push_back(robust_variance(std::move(squares)));
  }
  Variances out;
  if (x.empty()) return out;
  if (x.size() == 1) {
    out.noise = v[0] / 2.0;
    return out;
  }
  // Each variance is known to a relative precision: weight 1 / v^2.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1.0 / std::max(v[i] * v[i], 1e-24);
    sw += w;
    sx += w * x[i];
    sy += w * v[i];
    sxx += w * x[i] * x[i];
    sxy += w * x[i] * v[i];
  }
  const double det = sw * sxx - sx * sx;
  double slope = det > 0 ? (sw * sxy - sx * sy) / det : 0.0;
  slope = std::max(slope, 0.0);
  double intercept = (sy - slope * sx) / sw;
  if (intercept <= 0) {  // all walk: the noise is below what the lags resolve
    intercept = 0.0;
    slope = sxy / std::max(sxx, 1e-300);
  }
  out.walk = slope;
  out.noise = intercept / 2.0;
  return out;
}

}  // namespace

SmoothedTrack smooth_track(const ReferenceTrack& track) {
  SmoothedTrack out;
  out.track = track;
  out.variance_nT2.assign(track.t_s.size(), 0.0);
  const auto parts = segments(track);
  const Variances var = estimate_variances(track, parts);
  out.noise_nT = std::sqrt(var.noise);
  out.walk_nT_per_sqrt_s = std::sqrt(var.walk);
  // A floor on both, so that the filter's gains stay defined: a millionth of the other, or of
  // a 1 pT^2 when both are 0 (a synthetic track).
  const double r = std::max(var.noise, std::max(var.walk, 1e-6) * 1e-6);
  const double q = std::max(var.walk, r * 1e-9);
  for (const auto& [first, last] : parts) {
    const std::size_t n = last - first + 1;
    std::vector<Vec3> x(n), predicted(n);
    std::vector<double> p(n), p_predicted(n);
    // Forward (Kalman filter); the first sample starts it with its own noise.
    x[0] = *track.field_nT[first];
    p[0] = r;
    predicted[0] = x[0];
    p_predicted[0] = r;
    for (std::size_t k = 1; k < n; ++k) {
      const double dt = track.t_s[first + k] - track.t_s[first + k - 1];
      predicted[k] = x[k - 1];
      p_predicted[k] = p[k - 1] + q * dt;
      const double gain = p_predicted[k] / (p_predicted[k] + r);
      x[k] = predicted[k] + gain * (*track.field_nT[first + k] - predicted[k]);
      p[k] = (1.0 - gain) * p_predicted[k];
    }
    // Backward (Rauch-Tung-Striebel).
    for (std::size_t k = n - 1; k-- > 0;) {
      const double c = p[k] / p_predicted[k + 1];
      x[k] += c * (x[k + 1] - predicted[k + 1]);
      p[k] += c * c * (p[k + 1] - p_predicted[k + 1]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      out.track.field_nT[first + k] = x[k];
      out.variance_nT2[first + k] = p[k];
    }
  }
  return out;
}

std::optional<ReferenceMean> reference_mean(const SmoothedTrack& smoothed,
                                            const std::vector<double>& times_s) {
  if (times_s.empty()) return std::nullopt;
  ReferenceMean out;
  const auto& t = smoothed.track.t_s;
  for (const double at : times_s) {
    const auto field = reference_at(smoothed.track, at);
    if (!field) return std::nullopt;
    out.field_nT += *field;
    // The variance between the two samples around t, linearly as the field (the errors of
    // neighbours are nearly the same on a smoothed track, so their mean's is no smaller).
    const auto after = std::lower_bound(t.begin(), t.end(), at);
    const auto j = static_cast<std::size_t>(after - t.begin());
    const std::size_t i = t[j] == at ? j : j - 1;
    const double f = t[j] == at ? 0.0 : (at - t[i]) / (t[j] - t[i]);
    out.variance_nT2 += (1.0 - f) * smoothed.variance_nT2[i] + f * smoothed.variance_nT2[j];
  }
  const auto n = static_cast<double>(times_s.size());
  out.field_nT /= n;
  out.variance_nT2 /= n;
  return out;
}

}  // namespace rig::solver
