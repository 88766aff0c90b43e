// The lab field's drift from revisits of one attitude (issue 28, item 3), for a lab without a
// reference magnetometer: the procedure returns to a fixed attitude every N steps, and what its
// reading did between two visits is what the field did. Pure maths.
//
// At the revisit attitude R (sensor -> table) the sensor reads m_k = A R^T (B + d(t_k)) + b:
// b and B cancel in a difference, so d(t_k) - d(t_0) = R (m_k - m_0) when A is within a few
// 1e-3 of identity (a carrier's soft iron, a few 1e-2, scales the estimate by as much: on tens
// of nT of drift, tenths of an nT). Between visits the drift is taken as linear in time (a
// random walk's best estimate from its two ends), held constant before the first and after the
// last. A segment (a phase: the carrier comes in between two) starts from where the one before
// ended: what the field did during the change-over cannot be told from the carrier itself.
// A step between two visits far larger than the run's typical one (kJumpFactor times the
// median step, and more than the visits' own noise allows) is a disturbance that came or went
// between them (a lift, a car): when, the visits cannot tell, so the time between them has no
// estimate (a gap in the track) and its readings are left out of the fit.
#pragma once

#include <vector>

#include "rig/solver/drift.h"
#include "rig/solver/reading.h"

namespace rig::solver {

struct RevisitVisit {
  double t_s = 0.0;                 // the mean of the visit's sample times
  Vec3 measured_nT = Vec3::Zero();  // the visit's reading (the mean of its samples)
  double variance_nT2 = 0.0;        // of that mean, per axis (a sample's variance over n)
  int segment = 0;                  // nondecreasing in time: the phase it was taken in
};

inline constexpr double kJumpFactor = 4.0;

struct RevisitDrift {
  // The drift since the first visit, in the table frame, at each visit, with flat ends at
  // t_begin_s and t_end_s; its variance is each visit's own (the first visit's error is the
  // baseline's, common to every reading). max_gap_s is infinite: a revisit estimate is linear
  // between visits whatever their distance. For reference_mean() and correct_paired_drift().
  SmoothedTrack track;
  std::vector<Vec3> steps_nT;      // each visit's reading less the previous one's of its segment
                                   // (zero at a segment's first), sensor frame
  std::vector<double> drift_nT;    // |d(t_k) - d(t_0)| at each visit
  double moved_nT = 0.0;           // the norm of the drift's per-axis ranges (track_range_nT)
  std::vector<std::size_t> jumps;  // k: between visits k-1 and k the field jumped (a gap)
};

// `visits` in time order, all at the attitude of `rotation`; t_begin_s <= the first visit's
// time and t_end_s >= the last's. Throws std::invalid_argument for no visit, or times out of
// order.
RevisitDrift revisit_drift(const std::vector<RevisitVisit>& visits, const Mat3& rotation,
                           double t_begin_s, double t_end_s);

}  // namespace rig::solver
