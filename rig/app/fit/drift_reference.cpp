// `rig fit --drift` (drift_reference.h).
#include "fit/drift_reference.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string_view>

#include "common/iso_time.h"
#include "fit/drift_record.h"
#include "rig/db/reference_samples.h"
#include "rig/drivers/kinematics.h"

namespace rig::app {

namespace {

constexpr std::string_view kMovedUncorrected = "the field moved ";

std::string nt(double value, int decimals = 1) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// The reference's samples, in seconds since 1970 (the steps' clock), with the profile's limit.
solver::ReferenceTrack track_of(const std::vector<db::ReferenceSample>& samples,
                                const db::SessionRecord& session) {
  solver::ReferenceTrack track;
  if (session.rig_profile) {
    const auto profile = drivers::parse_profile(*session.rig_profile, "session rig profile");
    if (profile.reference) track.max_gap_s = profile.reference->max_gap_s;
  }
  for (const auto& s : samples) {
    track.t_s.push_back(static_cast<double>(s.time_us) * 1e-6);
    track.field_nT.push_back(s.field_nT);
  }
  return track;
}

}  // namespace

// When each step's samples were taken: its start plus each one's offset (seconds since 1970).
StepSampleTimes step_times(const db::Store& store, int64_t session_id) {
  StepSampleTimes out;
  for (const auto& step : store.steps(session_id)) {
    if (!step.started) continue;
    const auto start = iso8601_seconds(*step.started);
    if (!start) continue;
    auto& times = out[{step.phase, step.label}];
    for (const auto& s : store.samples(step.id)) times.push_back(*start + s.t_s);
  }
  return out;
}

DriftOutcome logged_reference(const db::Store& store, const db::SessionRecord& session,
                              const FitRequest& request,
                              std::optional<solver::SmoothedTrack>* track) {
  DriftOutcome out;
  const auto samples = db::reference_samples(store, session.id);
  out.logged = std::any_of(samples.begin(), samples.end(),
                           [](const db::ReferenceSample& s) { return s.field_nT.has_value(); });
  // Revisits when asked for, or by default (and for --drift none's warning) without a reference.
  if (request.drift == DriftChoice::kRevisits ||
      (!out.logged && request.drift != DriftChoice::kReference))
    return logged_revisits(store, session, request, track);
  if (request.drift == DriftChoice::kReference && !out.logged) {
    throw std::invalid_argument("--drift reference: session " + std::to_string(session.id) +
                                " has no reference magnetometer samples (its rig profile "
                                "needs a [reference_magnetometer] when it runs)");
  }
  if (!out.logged) return out;
  *track = solver::smooth_track(track_of(samples, session));
  out.moved_nT = solver::track_range_nT((*track)->track);
  out.reference_noise_nT = (*track)->noise_nT;
  return out;
}

DriftOutcome correct_pairs_for_drift(const db::Store& store, const db::SessionRecord& session,
                                     const FitRequest& request, const SensorFrame& frame,
                                     solver::ReadingColumns& pairs) {
  std::optional<solver::SmoothedTrack> track;
  DriftOutcome out = logged_reference(store, session, request, &track);
  if (!out.logged || request.drift == DriftChoice::kNone) return out;
  const auto times = step_times(store, session.id);
  std::vector<solver::PairTiming> timings;
  timings.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    solver::PairTiming t;
    const std::string label(pairs.label(i));
    // A pair without both times is off the track: counted as without a reference.
    const auto r = times.find({std::string(db::kReferencePhase), label});
    const auto c = times.find({std::string(db::kCarrierPhase), label});
    if (r != times.end()) t.reference_times_s = r->second;
    if (c != times.end()) t.carrier_times_s = c->second;
    const solver::Attitude a = pairs.attitude(i);
    t.rotation = frame.rotation(a);
    timings.push_back(t);
  }
  // A run's pairs (a reference is logged by runs only, never by an import): few enough for a
  // copy as pairs and back.
  auto corrected = solver::correct_paired_drift(pairs.pairs(), timings, *track);
  if (out.revisits) {
    // Revisits span the run: a pair they leave uncorrected lies in a jump, and is left out.
    std::vector<solver::ReadingPair> kept;
    for (std::size_t i = 0; i < corrected.pairs.size(); ++i)
      if (corrected.corrected[i]) kept.push_back(corrected.pairs[i]);
    out.left_out = static_cast<int>(corrected.pairs.size() - kept.size());
    corrected.without_reference = 0;
    corrected.pairs = std::move(kept);
  }
  pairs = solver::ReadingColumns(corrected.pairs);
  out.applied = true;
  out.without_reference = corrected.without_reference;
  out.scalar_only = corrected.scalar_only;
  out.correction_sigma_nT = corrected.correction_sigma_nT;
  return out;
}

void add_drift_notes(const DriftOutcome& drift, solver::FitResult& result) {
  // Recorded when the session logged a reference or revisits: a fit without either writes as it
  // did.
  if (!drift.logged) return;
  result.drift = drift_record(drift);
  if (drift.applied && drift.revisits) {
    std::string note = "drift: corrected by the revisits (" + drift.revisit_note + ")";
    if (drift.left_out > 0)
      note += "; " + std::to_string(drift.left_out) +
              " readings fall between two visits across which the field jumped (a disturbance "
              "came or went) and are left out of the fit";
    result.warnings.push_back(note);
    return;
  }
  if (drift.applied) {
    std::string note = "drift: corrected by the reference magnetometer (the field moved " +
                       nt(drift.moved_nT) + " nT over the run; the reference's own noise " +
                       nt(drift.reference_noise_nT, 2) + " nT, smoothed to " +
                       nt(drift.correction_sigma_nT, 2) + " nT per axis in a corrected reading)";
    if (drift.without_reference > 0)
      note += "; " + std::to_string(drift.without_reference) +
              " readings had no reference (a gap longer than max_gap_s) and are uncorrected";
    if (drift.scalar_only > 0)
      note += "; " + std::to_string(drift.scalar_only) +
              " readings have a reference total only and are uncorrected";
    result.warnings.push_back(note);
    return;
  }
  // The residual after the fit is what the noise allows; a field that moved more than that is
  // in the fit.
  const double noise = result.fit_set.after.rms;
  if (drift.moved_nT > noise) {
    result.warnings.push_back(std::string(kMovedUncorrected) + nt(drift.moved_nT) +
                              " nT over the run, more than the noise (" + nt(noise) +
                              " nT RMS after the fit), and no correction was applied "
                              "(--drift none)");
  }
}

std::optional<std::string> uncorrected_drift_warning(const solver::FitResult& result) {
  for (const auto& w : result.warnings)
    if (w.starts_with(kMovedUncorrected)) return w;
  return std::nullopt;
}

}  // namespace rig::app
