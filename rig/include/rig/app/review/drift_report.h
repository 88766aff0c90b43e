// The report's account of the lab field's drift (issue 28, item 4), from what the fit stored
// (solver::DriftRecord), computed here once for every renderer (text, HTML, the session page;
// JSON carries the record itself in the fit's result), and the one sentence every export and
// the certificate carry (item 5). The drift timeline: the reference's variation over the run,
// bounded whatever the number of samples.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/db/reference_samples.h"
#include "rig/db/store.h"
#include "rig/solver/fit.h"

namespace rig::app {

// "drift correction: reference (...)", "drift correction: none (...)": which correction the fit
// applied, how far the field moved and, for the reference, its own noise. Names a correction it
// does not know (a later method) as stored, with the figures stored with it. A fit without a
// record (no reference logged, or stored before rig recorded it) applied none.
std::string drift_statement(const solver::FitResult& result);

struct DriftComparisonRow {
  std::string set;   // "fit", "test"
  std::string when;  // "with the correction", "without (refit, --drift none)"
  solver::SetSummary summary;
};

struct DriftReport {
  std::string correction;  // as stored: none, reference, revisits, ...
  std::string statement;   // drift_statement()
  // With and without the correction, each set's before/after (empty unless one was applied).
  std::vector<DriftComparisonRow> rows;
};

// None for a fit without a drift record (stored before it, or an orthogonality fit).
std::optional<DriftReport> drift_report(const solver::FitResult& result);

// The timeline's bounds: the reference's 10^5 samples of a long run become at most this many
// points a series, and the steps at most this many bands.
inline constexpr std::size_t kDriftTimelinePoints = 600;

struct DriftTimeline {
  // Seconds since the run's first step or reference sample (whichever came first); the
  // variation per axis (table frame) from the first stretch's start, each point the mean of the
  // samples in its slice of time; NaN where a gap breaks the line.
  std::vector<double> t_s;
  std::array<std::vector<double>, 3> variation_nT;
  std::vector<std::pair<double, double>> step_bands_s;  // when steps were sampling
  int64_t samples = 0;                                  // with a field
  int64_t failures = 0;                                 // reads that failed
  int gaps = 0;  // breaks: failed reads or samples further apart than max_gap_s
  double max_gap_s = 0;
};

// From the samples (time order) and the steps' start and end times (seconds since 1970),
// in time linear in the samples and steps.
DriftTimeline drift_timeline(const std::vector<db::ReferenceSample>& samples,
                             const std::vector<std::pair<double, double>>& steps_s,
                             double max_gap_s, std::size_t max_points = kDriftTimelinePoints);

// The session's timeline from the store (its steps read unless given); none when it logged
// no reference sample.
std::optional<DriftTimeline> session_drift_timeline(
    const db::Store& store, const db::SessionRecord& session,
    const std::vector<db::StepRecord>* steps = nullptr);

// The <svg> of a timeline (rig::plot), for the HTML report, the session page and the live page.
std::string drift_timeline_svg(const DriftTimeline& timeline);

}  // namespace rig::app
