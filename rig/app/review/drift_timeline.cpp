// The drift timeline (drift_report.h): the reference's samples of a run, 10^5 of them or more,
// in a bounded number of slices of the run's time. Each slice is the mean of its samples (the
// reference's noise averages out; the drift, slow against a slice, stays); a gap (a failed read,
// or samples further apart than the profile's max_gap_s, across which the fit interpolates
// nothing either) breaks the line, inside a slice too: each slice holds what came before its
// first break and what came after, so that a point never spans a gap and a slice gives at most
// two points.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/iso_time.h"
#include "rig/app/review/drift_report.h"
#include "rig/drivers/profile.h"
#include "rig/plot/line_chart.h"

namespace rig::app {
namespace {

constexpr double kGapNaN = std::numeric_limits<double>::quiet_NaN();

struct SliceMean {
  double t = 0;
  solver::Vec3 field = solver::Vec3::Zero();
  int64_t n = 0;
  void add(double t_s, const solver::Vec3& f) {
    t += t_s;
    field += f;
    ++n;
  }
};

struct TimeSlice {
  SliceMean part[2];
  bool break_before = false;  // a gap between the previous slice's last sample and this one's first
  bool break_inside = false;  // part[1] follows a gap after part[0]
};

}  // namespace

DriftTimeline drift_timeline(const std::vector<db::ReferenceSample>& samples,
                             const std::vector<std::pair<double, double>>& steps_s,
                             double max_gap_s, std::size_t max_points) {
  DriftTimeline out;
  out.max_gap_s = max_gap_s;
  const std::size_t n = std::max<std::size_t>(1, max_points);
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const auto& s : samples) {
    const double t = static_cast<double>(s.time_us) * 1e-6;
    t0 = std::min(t0, t), t1 = std::max(t1, t);
  }
  for (const auto& [a, b] : steps_s) t0 = std::min(t0, a), t1 = std::max(t1, b);
  if (t0 > t1) return out;
  const double width = t1 > t0 ? (t1 - t0) / static_cast<double>(n) : 1.0;
  const auto slice_of = [&](double t) {
    return std::min(n - 1, static_cast<std::size_t>(std::max(0.0, (t - t0) / width)));
  };

  std::vector<TimeSlice> slices(n);
  std::optional<double> last_good;  // the time of the last sample with a field
  std::size_t last_slice = 0;
  bool failed = false;  // a failed read since last_good
  for (const auto& s : samples) {
    const double t = static_cast<double>(s.time_us) * 1e-6;
    if (!s.field_nT) {
      ++out.failures;
      failed = true;
      continue;
    }
    ++out.samples;
    const std::size_t k = slice_of(t);
    if (last_good && (failed || t - *last_good > max_gap_s)) {
      ++out.gaps;
      if (k == last_slice)
        slices[k].break_inside = true;
      else
        slices[k].break_before = true;
    }
    slices[k].part[slices[k].break_inside ? 1 : 0].add(t, *s.field_nT);
    last_good = t, last_slice = k, failed = false;
  }

  std::optional<solver::Vec3> base;  // the first point's field: the variation is from it
  const auto emit = [&](double t, const solver::Vec3& v) {
    out.t_s.push_back(t);
    for (int a = 0; a < 3; ++a) out.variation_nT[static_cast<std::size_t>(a)].push_back(v(a));
  };
  const auto emit_break = [&] {
    if (!out.t_s.empty() && !std::isnan(out.variation_nT[0].back()))
      emit(out.t_s.back(), solver::Vec3::Constant(kGapNaN));
  };
  const auto emit_mean = [&](const SliceMean& m) {
    if (m.n == 0) return;
    const solver::Vec3 field = m.field / static_cast<double>(m.n);
    if (!base) base = field;
    emit(m.t / static_cast<double>(m.n) - t0, field - *base);
  };
  for (const auto& slice : slices) {
    if (slice.break_before) emit_break();
    emit_mean(slice.part[0]);
    if (slice.break_inside) emit_break();
    emit_mean(slice.part[1]);
  }

  // The steps: each its own band when they are few enough, else the slices any step was
  // sampling in, merged into bands.
  if (steps_s.size() <= n) {
    for (const auto& [a, b] : steps_s) out.step_bands_s.push_back({a - t0, b - t0});
    return out;
  }
  std::vector<bool> busy(n, false);
  for (const auto& [a, b] : steps_s)
    for (std::size_t k = slice_of(a); k <= slice_of(std::max(a, b)); ++k) busy[k] = true;
  for (std::size_t k = 0; k < n; ++k) {
    if (!busy[k]) continue;
    std::size_t end = k;
    while (end + 1 < n && busy[end + 1]) ++end;
    out.step_bands_s.push_back(
        {static_cast<double>(k) * width, std::min(t1 - t0, static_cast<double>(end + 1) * width)});
    k = end;
  }
  return out;
}

std::optional<DriftTimeline> session_drift_timeline(const db::Store& store,
                                                    const db::SessionRecord& session,
                                                    const std::vector<db::StepRecord>* steps) {
  // A count first: a session without a reference (any import, most runs) reads nothing more.
  if (db::reference_summary(store, session.id).samples == 0) return std::nullopt;
  double max_gap_s = drivers::ReferenceMagnetometerProfile{}.max_gap_s;
  if (session.rig_profile) {
    const auto profile = drivers::parse_profile(*session.rig_profile, "session rig profile");
    if (profile.reference) max_gap_s = profile.reference->max_gap_s;
  }
  std::vector<db::StepRecord> read;
  if (!steps) {
    read = store.steps(session.id);
    steps = &read;
  }
  std::vector<std::pair<double, double>> spans;
  for (const auto& step : *steps) {
    if (!step.started || !step.finished) continue;
    const auto a = iso8601_seconds(*step.started), b = iso8601_seconds(*step.finished);
    if (a && b) spans.push_back({*a, *b});
  }
  return drift_timeline(db::reference_samples(store, session.id), spans, max_gap_s);
}

std::string drift_timeline_svg(const DriftTimeline& timeline) {
  plot::LineChart chart;
  chart.label = "The reference magnetometer's variation over the run, per axis (table frame)";
  chart.x_label = "time since the run began, s";
  chart.y_label = "variation, nT";
  const char* axes[] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    plot::LineSeries series{axes[a], std::string("axis-") + axes[a], {}};
    series.points.reserve(timeline.t_s.size());
    for (std::size_t i = 0; i < timeline.t_s.size(); ++i)
      series.points.push_back({timeline.t_s[i], timeline.variation_nT[a][i]});
    chart.series.push_back(std::move(series));
  }
  for (const auto& [a, b] : timeline.step_bands_s)
    chart.bands.push_back({a, b, "band-step", "steps sampling"});
  return plot::render_line_chart(chart);
}

}  // namespace rig::app
