// The attitude and scalar models through the lab field (drift_reference.h, issue 28 item 3):
// F_i = R_i^T (B + d(t_i)), B the site's field, d the reference's variation since the run began.
#include <cmath>

#include "fit/drift_reference.h"

namespace rig::app {

DriftOutcome vary_lab_field_for_drift(const db::Store& store, const db::SessionRecord& session,
                                      const FitRequest& request, const std::string& phase,
                                      std::vector<solver::OrientedReading>& readings) {
  std::optional<solver::SmoothedTrack> track;
  DriftOutcome out = logged_reference(store, session, request, &track);
  if (!out.logged || request.drift == DriftChoice::kNone) return out;
  // The variation since the track's first field (a gap at the start moves it to the first
  // sample the reference gave); the field then is estimated with the fit
  // (fit_attitude_for_drift), the scalar model's total taken as the site's.
  std::optional<solver::Vec3> baseline;
  for (const auto& f : track->track.field_nT) {
    if (f) {
      baseline = *f;
      break;
    }
  }
  const StepSampleTimes times = step_times(store, session.id);
  double variance_sum = 0.0;
  int varied = 0;
  for (auto& r : readings) {
    const auto at = times.find({phase, r.label});
    const auto mean = at == times.end() ? std::nullopt : solver::reference_mean(*track, at->second);
    if (!mean) {
      ++out.without_reference;
      continue;
    }
    r.lab_variation_nT = mean->field_nT - *baseline;
    variance_sum += mean->variance_nT2;
    ++varied;
  }
  if (out.revisits) {
    // Revisits span the run: a reading without an estimate lies in a jump, and is left out.
    const auto before = readings.size();
    std::erase_if(readings, [&](const solver::OrientedReading& r) {
      const auto at = times.find({phase, r.label});
      return at == times.end() || !solver::reference_mean(*track, at->second);
    });
    out.left_out = static_cast<int>(before - readings.size());
    out.without_reference = 0;
  }
  out.applied = true;
  if (varied > 0) out.correction_sigma_nT = std::sqrt(variance_sum / varied);
  return out;
}

solver::FitResult fit_attitude_for_drift(const DriftOutcome& drift,
                                         const std::vector<solver::OrientedReading>& readings,
                                         const solver::FitOptions& options,
                                         const std::string& chain) {
  return drift.applied ? solver::fit_attitude_from_start(readings, options, chain)
                       : solver::fit_attitude(readings, options, chain);
}

}  // namespace rig::app
