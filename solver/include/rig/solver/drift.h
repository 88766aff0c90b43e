// The lab field's drift, from a reference magnetometer logged beside the rig (issue 28). Pure
// maths: the reference's samples in, each reading's variation out.
//
// A fixed reference (a variometer) reads B(t) = B0 + d(t) in the table frame, d the drift. The
// paired model (Fm = A F + b, DESIGN.md) takes a reading F without the carrier and Fm with it,
// minutes apart: whatever the field did between the two goes into b. The sensor at attitude R
// (sensor -> table) sees R^T d of the drift, so F is moved to the carrier phase's time:
//   F' = F + R^T (B(t_carrier) - B(t_reference)).
// The sensor's own scale and non-orthogonality act on that difference too; they are within a
// few 1e-3 of identity, so on tens of nT of drift they leave hundredths of an nT.
// B(t) is the reference smoothed (smooth_track) and averaged over the times of the step's own
// samples (a reading is their mean, so the drift in it is the drift's mean over them): a point
// of the raw track would add the reference's own noise to every corrected reading, twice.
#pragma once

#include <optional>
#include <vector>

#include "rig/solver/reading.h"

namespace rig::solver {

struct ReferenceTrack {
  std::vector<double> t_s;                    // increasing, seconds on the readings' clock
  std::vector<std::optional<Vec3>> field_nT;  // none: the reference did not answer then
  double max_gap_s = 10.0;                    // never interpolated across a longer gap
};

// The reference's field at t: linear between the two samples around t, when both have a field
// and are at most max_gap_s apart; none outside the track or in a gap.
std::optional<Vec3> reference_at(const ReferenceTrack& track, double t_s);

// How far the field moved over the track: the norm of its per-axis ranges, |max - min| (nT).
// Of a smoothed track (smooth_track), so that a still day's noise does not count as a move.
double track_range_nT(const ReferenceTrack& track);

// The track smoothed (reference_smoothing.cpp: a random walk seen through white noise, its
// two variances estimated from the track, the Rauch-Tung-Striebel smoother, never across a
// gap): the same times, the smoothed fields, and each one's variance (nT^2, per axis).
struct SmoothedTrack {
  ReferenceTrack track;
  std::vector<double> variance_nT2;
  double noise_nT = 0.0;            // the reference's own noise, 1 sigma of a sample per axis
  double walk_nT_per_sqrt_s = 0.0;  // the drift's random walk, as estimated
};
SmoothedTrack smooth_track(const ReferenceTrack& track);

// The smoothed field's mean over a step's sample times and that mean's variance (nT^2, per
// axis); none when any of the times is off the track or in a gap.
struct ReferenceMean {
  Vec3 field_nT = Vec3::Zero();
  double variance_nT2 = 0.0;
};
std::optional<ReferenceMean> reference_mean(const SmoothedTrack& smoothed,
                                            const std::vector<double>& times_s);

// When a pair's two phases took their samples (seconds on the track's clock), and its
// attitude's rotation (sensor -> table).
struct PairTiming {
  std::vector<double> reference_times_s;
  std::vector<double> carrier_times_s;
  Mat3 rotation = Mat3::Identity();
};

struct PairedDriftCorrection {
  std::vector<ReadingPair> pairs;   // with their references moved; the others as they were
  std::vector<bool> corrected;      // per pair: was it moved
  int without_reference = 0;        // pairs whose times fall in a gap (or off the track)
  int scalar_only = 0;              // pairs with a reference total only: not corrected
  double reference_noise_nT = 0.0;  // SmoothedTrack::noise_nT
  // What the correction adds to a corrected reference reading: 1 sigma per axis, the RMS over
  // the corrected pairs (0 when none was).
  double correction_sigma_nT = 0.0;
};

// Moves each pair's reference reading to its carrier phase's time (above). `timings[i]` is
// pairs[i]'s. Throws std::invalid_argument when the sizes differ.
PairedDriftCorrection correct_paired_drift(const std::vector<ReadingPair>& pairs,
                                           const std::vector<PairTiming>& timings,
                                           const SmoothedTrack& smoothed);

}  // namespace rig::solver
