// `rig fit --drift revisits` (drift_reference.h, issue 28 item 3): the lab field's drift from
// the procedure's revisits of one attitude (procedures/revisits.h), estimated in
// solver/revisit_drift.h, and then taken out as the reference magnetometer's would be.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>

#include "common/iso_time.h"
#include "fit/drift_reference.h"
#include "rig/procedures/revisits.h"
#include "rig/solver/revisit_drift.h"

namespace rig::app {

namespace {

// The most differences the note lists: a run of many revisits says the largest and its count.
constexpr std::size_t kListedRevisitDifferences = 12;

std::string revisit_nt(double value, int decimals = 1) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

struct RevisitStep {
  const db::StepRecord* step = nullptr;
  double t_s = 0.0;
};

drivers::KinematicChain revisit_chain(const FitRequest& request, const db::SessionRecord& session) {
  if (request.chain) return *request.chain;
  if (!session.rig_profile) return {};
  return drivers::parse_profile(*session.rig_profile, "session rig profile").kinematics;
}

std::string note_of(const std::string& label, const solver::RevisitDrift& drift) {
  std::string differences;
  double largest = 0.0;
  for (std::size_t k = 0; k < drift.steps_nT.size(); ++k) {
    largest = std::max(largest, drift.steps_nT[k].norm());
    if (k > 0 && k <= kListedRevisitDifferences)
      differences += (differences.size() ? ", " : "") + revisit_nt(drift.steps_nT[k].norm());
  }
  if (drift.steps_nT.size() > kListedRevisitDifferences + 1) differences += ", ...";
  return std::to_string(drift.steps_nT.size()) + " visits of '" + label +
         "'; each visit's difference from the one before, |m_k - m_k-1|: " + differences +
         " nT (largest " + revisit_nt(largest) +
         "); the estimated drift, piecewise linear between " + "visits, moved " +
         revisit_nt(drift.moved_nT) + " nT over the run and ends " +
         revisit_nt(drift.drift_nT.back()) + " nT from its start";
}

}  // namespace

DriftOutcome logged_revisits(const db::Store& store, const db::SessionRecord& session,
                             const FitRequest& request,
                             std::optional<solver::SmoothedTrack>* track) {
  DriftOutcome out;
  const auto none = [&] {
    if (request.drift == DriftChoice::kRevisits)
      throw std::invalid_argument("--drift revisits: session " + std::to_string(session.id) +
                                  " has no revisits (a procedure's [drift] revisit_every = N "
                                  "makes them)");
    return out;
  };
  // Only a run has revisits: an import (no profile) is not read step by step, which for one of
  // 10^5 readings would cost its steps' memory (issue 25).
  if (!session.rig_profile) return none();
  const auto steps = store.steps(session.id);
  // Which labels were revisited, in which phase: their own steps are visits too.
  std::set<std::pair<std::string, std::string>> revisited;
  for (const auto& s : steps)
    if (const auto r = procedures::parse_revisit_label(s.label)) revisited.insert({s.phase, r->of});
  if (revisited.empty()) return none();
  const StepSampleTimes times = step_times(store, session.id);
  std::vector<RevisitStep> visits;
  double begin = std::numeric_limits<double>::infinity();
  double end = -begin;
  for (const auto& s : steps) {
    if (s.status != db::StepStatus::kCompleted || !s.mean_nT) continue;
    const auto at = times.find({s.phase, s.label});
    if (at == times.end() || at->second.empty()) continue;
    const auto& t = at->second;
    begin = std::min(begin, *std::min_element(t.begin(), t.end()));
    end = std::max(end, *std::max_element(t.begin(), t.end()));
    const auto r = procedures::parse_revisit_label(s.label);
    if (!r && !revisited.contains({s.phase, s.label})) continue;
    const double mean = std::accumulate(t.begin(), t.end(), 0.0) / static_cast<double>(t.size());
    visits.push_back({&s, mean});
  }
  if (visits.size() < 2) return none();
  std::sort(visits.begin(), visits.end(),
            [](const RevisitStep& a, const RevisitStep& b) { return a.t_s < b.t_s; });
  std::vector<solver::RevisitVisit> input;
  int segment = 0;
  for (std::size_t k = 0; k < visits.size(); ++k) {
    const db::StepRecord& s = *visits[k].step;
    if (k > 0 && visits[k - 1].step->phase != s.phase) ++segment;
    const double n = std::max(1, s.sample_count);
    const double variance = s.stddev_nT ? s.stddev_nT->squaredNorm() / 3.0 / n : 0.0;
    input.push_back({visits[k].t_s, *s.mean_nT, variance, segment});
  }
  const db::StepRecord& first = *visits.front().step;
  const SensorFrame frame = sensor_frame(store, session, revisit_chain(request, session));
  const solver::RevisitDrift drift = solver::revisit_drift(
      input, frame.rotation(first.measured.value_or(first.commanded)), begin, end);
  const auto base = procedures::parse_revisit_label(first.label);
  out.logged = true;
  out.revisits = true;
  out.moved_nT = drift.moved_nT;
  out.reference_noise_nT = drift.track.noise_nT;
  out.revisit_note = note_of(base ? base->of : first.label, drift);
  *track = drift.track;
  return out;
}

bool drop_revisit_pairs(solver::ReadingColumns& pairs) {
  bool any = false;
  for (std::size_t i = 0; i < pairs.size() && !any; ++i)
    any = procedures::parse_revisit_label(pairs.label(i)).has_value();
  if (!any) return false;
  solver::ReadingColumns kept;
  kept.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (!procedures::parse_revisit_label(pairs.label(i))) kept.push_back(pairs.pair(i));
  pairs = std::move(kept);
  return true;
}

}  // namespace rig::app
