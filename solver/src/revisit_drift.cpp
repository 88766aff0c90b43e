// The drift from revisits of one attitude (revisit_drift.h).
#include "rig/solver/revisit_drift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rig::solver {

namespace {

// The visits k whose step from the one before is a jump (revisit_drift.h): above kJumpFactor
// times the median step of the run and above kJumpFactor times the two visits' own noise.
std::vector<std::size_t> jumps_of(const std::vector<RevisitVisit>& visits) {
  std::vector<double> sizes;
  for (std::size_t k = 1; k < visits.size(); ++k)
    if (visits[k].segment == visits[k - 1].segment)
      sizes.push_back((visits[k].measured_nT - visits[k - 1].measured_nT).norm());
  std::vector<std::size_t> out;
  if (sizes.size() < 3) return out;  // too few steps to know a typical one
  std::nth_element(sizes.begin(), sizes.begin() + static_cast<long>(sizes.size() / 2), sizes.end());
  const double typical = sizes[sizes.size() / 2];
  for (std::size_t k = 1; k < visits.size(); ++k) {
    if (visits[k].segment != visits[k - 1].segment) continue;
    const double step = (visits[k].measured_nT - visits[k - 1].measured_nT).norm();
    const double noise = std::sqrt(3.0 * (visits[k].variance_nT2 + visits[k - 1].variance_nT2));
    if (step > kJumpFactor * typical && step > kJumpFactor * noise) out.push_back(k);
  }
  return out;
}

}  // namespace

RevisitDrift revisit_drift(const std::vector<RevisitVisit>& visits, const Mat3& rotation,
                           double t_begin_s, double t_end_s) {
  if (visits.empty()) throw std::invalid_argument("revisit_drift: no visit");
  for (std::size_t k = 1; k < visits.size(); ++k)
    if (visits[k].t_s < visits[k - 1].t_s || visits[k].segment < visits[k - 1].segment)
      throw std::invalid_argument("revisit_drift: visits out of time order");
  if (t_begin_s > visits.front().t_s || t_end_s < visits.back().t_s)
    throw std::invalid_argument("revisit_drift: the span does not hold the visits");
  RevisitDrift out;
  ReferenceTrack& track = out.track.track;
  track.max_gap_s = std::numeric_limits<double>::infinity();
  const auto add = [&](double t, const std::optional<Vec3>& d, double variance) {
    track.t_s.push_back(t);
    track.field_nT.push_back(d);
    out.track.variance_nT2.push_back(variance);
  };
  out.jumps = jumps_of(visits);
  Vec3 drift = Vec3::Zero();  // in the table frame, since the first visit
  double noise2 = 0.0;
  if (t_begin_s < visits.front().t_s) add(t_begin_s, drift, visits.front().variance_nT2);
  for (std::size_t k = 0; k < visits.size(); ++k) {
    const RevisitVisit& v = visits[k];
    const bool continues = k > 0 && visits[k - 1].segment == v.segment;
    // No estimate between the two visits of a jump: a point without a field halfway.
    if (std::find(out.jumps.begin(), out.jumps.end(), k) != out.jumps.end())
      add(0.5 * (visits[k - 1].t_s + v.t_s), std::nullopt, v.variance_nT2);
    const Vec3 step = continues ? Vec3(v.measured_nT - visits[k - 1].measured_nT) : Vec3::Zero();
    drift += rotation * step;
    out.steps_nT.push_back(step);
    out.drift_nT.push_back(drift.norm());
    // Two visits at the same time (a segment's last and the next one's first) would make the
    // interpolation divide by zero: the later one alone stands.
    if (!track.t_s.empty() && track.t_s.back() == v.t_s) {
      track.field_nT.back() = drift;
      out.track.variance_nT2.back() = v.variance_nT2;
    } else {
      add(v.t_s, drift, v.variance_nT2);
    }
    noise2 += v.variance_nT2;
  }
  if (t_end_s > visits.back().t_s) add(t_end_s, drift, visits.back().variance_nT2);
  out.track.noise_nT = std::sqrt(noise2 / static_cast<double>(visits.size()));
  out.moved_nT = track_range_nT(track);
  return out;
}

}  // namespace rig::solver
