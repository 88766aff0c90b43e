// The lab field's drift from a reference magnetometer (drift.h).
#include "rig/solver/drift.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rig::solver {

std::optional<Vec3> reference_at(const ReferenceTrack& track, double t_s) {
  const auto& t = track.t_s;
  if (t.empty() || t_s < t.front() || t_s > t.back()) return std::nullopt;
  // The first sample after t (or at it), and the one before.
  auto after = std::lower_bound(t.begin(), t.end(), t_s);
  const auto j = static_cast<std::size_t>(after - t.begin());
  if (t[j] == t_s) return track.field_nT[j];
  const std::size_t i = j - 1;
  const auto& a = track.field_nT[i];
  const auto& b = track.field_nT[j];
  if (!a || !b || t[j] - t[i] > track.max_gap_s) return std::nullopt;
  const double f = (t_s - t[i]) / (t[j] - t[i]);
  return Vec3((1.0 - f) * *a + f * *b);
}

double track_range_nT(const ReferenceTrack& track) {
  std::optional<Vec3> lo, hi;
  for (const auto& f : track.field_nT) {
    if (!f) continue;
    lo = lo ? Vec3(lo->cwiseMin(*f)) : *f;
    hi = hi ? Vec3(hi->cwiseMax(*f)) : *f;
  }
  return lo ? (*hi - *lo).norm() : 0.0;
}

PairedDriftCorrection correct_paired_drift(const std::vector<ReadingPair>& pairs,
                                           const std::vector<PairTiming>& timings,
                                           const SmoothedTrack& smoothed) {
  if (pairs.size() != timings.size())
    throw std::invalid_argument("correct_paired_drift: one timing per pair");
  PairedDriftCorrection out;
  out.pairs = pairs;
  out.corrected.assign(pairs.size(), false);
  out.reference_noise_nT = smoothed.noise_nT;
  double variance_sum = 0.0;
  int corrected = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    ReadingPair& p = out.pairs[i];
    if (!p.reference_nT) {
      ++out.scalar_only;
      continue;
    }
    const auto then = reference_mean(smoothed, timings[i].reference_times_s);
    const auto now = reference_mean(smoothed, timings[i].carrier_times_s);
    if (!then || !now) {
      ++out.without_reference;
      continue;
    }
    *p.reference_nT += timings[i].rotation.transpose() * (now->field_nT - then->field_nT);
    p.reference_total_nT = p.reference_nT->norm();
    // The two means' errors are independent when the phases are minutes apart (and a rotation
    // keeps a variance that is the same on every axis).
    variance_sum += then->variance_nT2 + now->variance_nT2;
    out.corrected[i] = true;
    ++corrected;
  }
  if (corrected > 0) out.correction_sigma_nT = std::sqrt(variance_sum / corrected);
  return out;
}

}  // namespace rig::solver
