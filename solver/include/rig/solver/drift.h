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

// How far the field moved over the track: the largest distance between two of its samples'
// fields, per axis range, |max - min| (nT).
double track_range_nT(const ReferenceTrack& track);

// When a pair's two phases were sampled (the mean time of each step's samples), and its
// attitude's rotation (sensor -> table).
struct PairTiming {
  double reference_t_s = 0.0;
  double carrier_t_s = 0.0;
  Mat3 rotation = Mat3::Identity();
};

struct PairedDriftCorrection {
  std::vector<ReadingPair> pairs;  // with their references moved; the others as they were
  int without_reference = 0;       // pairs whose times fall in a gap (or off the track)
  int scalar_only = 0;             // pairs with a reference total only: not corrected
};

// Moves each pair's reference reading to its carrier phase's time (above). `timings[i]` is
// pairs[i]'s. Throws std::invalid_argument when the sizes differ.
PairedDriftCorrection correct_paired_drift(const std::vector<ReadingPair>& pairs,
                                           const std::vector<PairTiming>& timings,
                                           const ReferenceTrack& track);

}  // namespace rig::solver
