// `rig fit --drift reference|none` (issue 28, item 3): the lab field's drift, logged by the
// reference magnetometer through the run, taken out of the paired model's references (the
// maths in solver/drift.h). Private to rig/app.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fit/sensor_frame.h"
#include "rig/app/fit/session_fit.h"
#include "rig/solver/drift.h"
#include "rig/solver/reading_columns.h"

namespace rig::app {

struct DriftOutcome {
  bool logged = false;       // the session has reference samples (or revisits, below)
  bool revisits = false;     // the track is the revisits' estimate (drift_revisits.cpp)
  std::string revisit_note;  // which attitude, how many visits, the differences, the estimate
  int left_out = 0;          // revisits: readings between the two visits of a jump, not fitted
  bool applied = false;      // the pairs were corrected
  int without_reference = 0;
  int scalar_only = 0;
  double moved_nT = 0.0;            // how far the field moved over the run (solver::track_range_nT)
  double reference_noise_nT = 0.0;  // solver::PairedDriftCorrection's, when applied
  double correction_sigma_nT = 0.0;  // idem
};

// The session's reference track, smoothed (into *track), and what it says of the run: logged
// or not, how far the field moved, the reference's own noise. Throws std::invalid_argument for
// --drift reference on a session without reference samples.
DriftOutcome logged_reference(const db::Store& store, const db::SessionRecord& session,
                              const FitRequest& request,
                              std::optional<solver::SmoothedTrack>* track);

// When each step's samples were taken, by (phase, label): seconds since 1970, the track's clock.
using StepSampleTimes = std::map<std::pair<std::string, std::string>, std::vector<double>>;
StepSampleTimes step_times(const db::Store& store, int64_t session_id);

// Corrects `pairs` (the session's, in reading_pairs order) when the request and the session
// allow: --drift reference, or by default when a reference was logged. Throws
// std::invalid_argument for --drift reference on a session without reference samples.
DriftOutcome correct_pairs_for_drift(const db::Store& store, const db::SessionRecord& session,
                                     const FitRequest& request, const SensorFrame& frame,
                                     solver::ReadingColumns& pairs);

// What the fit says about it: the correction applied and the readings it could not correct,
// or, without a correction, a warning when the field moved more than the fit's residual noise.
// The attitude model's readings of `phase` (and the scalar model's, which take their totals
// from them) through the lab field: each one's lab_variation_nT is the smoothed reference's
// mean over the step's sample times less its value when the run began (the site's field is the
// field then). When the request and the session allow, as correct_pairs_for_drift.
DriftOutcome vary_lab_field_for_drift(const db::Store& store, const db::SessionRecord& session,
                                      const FitRequest& request, const std::string& phase,
                                      std::vector<solver::OrientedReading>& readings);

void add_drift_notes(const DriftOutcome& drift, solver::FitResult& result);

// The attitude model of `readings` (drift_lab_field.cpp): with the drift applied, the lab field
// the variation starts from is estimated with the fit (solver::fit_attitude_from_start), so that
// what the field did before the track's first sample does not stay in it.
solver::FitResult fit_attitude_for_drift(const DriftOutcome& drift,
                                         const std::vector<solver::OrientedReading>& readings,
                                         const solver::FitOptions& options,
                                         const std::string& chain);

// The drift from the session's revisits (drift_revisits.cpp), as logged_reference gives the
// reference's: the outcome says whether there were revisits; *track is their estimate. Throws
// std::invalid_argument for --drift revisits on a session without revisits.
DriftOutcome logged_revisits(const db::Store& store, const db::SessionRecord& session,
                             const FitRequest& request,
                             std::optional<solver::SmoothedTrack>* track);

// Drops the revisits' pairs from `pairs` (they measure the drift, they are not attitudes of
// their own); true when there were any.
bool drop_revisit_pairs(solver::ReadingColumns& pairs);

}  // namespace rig::app
