#include "rig/app/run/live.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "common/iso_time.h"
#include "rig/app/common/display_text.h"
#include "rig/app/review/drift_report.h"
#include "rig/drivers/profile.h"
#include "rig/plot/sphere_map.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"

namespace rig::app {

namespace {

using nlohmann::json;

json number_or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json text_or_null(const std::optional<double>& seconds) {
  return seconds ? json(duration_text(*seconds)) : json(nullptr);
}

// The plan the run walks, made again from the texts stored with the session; none for an
// import, or texts that no longer plan (the run itself would have refused them).
std::optional<procedures::Plan> stored_plan(const db::SessionRecord& s) {
  if (!s.procedure || !s.rig_profile) return std::nullopt;
  try {
    return procedures::plan(procedures::parse_procedure(*s.procedure, "stored procedure"),
                            drivers::parse_profile(*s.rig_profile, "stored profile"));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// When the run being shown started: its latest resume, else the session's creation.
std::optional<double> run_start(const db::SessionRecord& s,
                                const std::vector<db::EventRecord>& events) {
  for (auto e = events.rbegin(); e != events.rend(); ++e)
    if (e->kind == "resumed") return iso8601_seconds(e->time);
  return iso8601_seconds(s.created);
}

std::string coverage_svg(const std::vector<db::StepRecord>& steps) {
  plot::SphereMap map;
  map.label = "Measured field directions so far, sensor frame, Lambert azimuthal equal-area";
  plot::SphereSeries measured{"measured", "set-fit", {}, {}};
  for (const auto& s : steps) {
    if (!s.mean_nT || s.status != db::StepStatus::kCompleted) continue;
    measured.directions.push_back({s.mean_nT->x(), s.mean_nT->y(), s.mean_nT->z()});
    measured.tooltips.push_back(s.phase + " " + s.label);
  }
  map.series.push_back(std::move(measured));
  return plot::render_sphere_map(map);
}

}  // namespace

LiveRun live_run(const db::Store& store, int64_t session_id) {
  LiveRun live;
  live.summary = session_summary(store, session_id);
  const db::SessionRecord& s = live.summary.record;
  live.running = s.status == db::SessionStatus::kRunning;
  live.axes = session_axes(s);
  const std::vector<db::StepRecord> steps = store.steps(session_id);

  // Each stored step's own time (start to end: no homing, no prompt between steps in it).
  std::map<std::pair<std::string, std::string>, std::optional<double>> stored;
  std::optional<double> last_end;
  for (const auto& step : steps) {
    const auto started = step.started ? iso8601_seconds(*step.started) : std::nullopt;
    const auto finished = step.finished ? iso8601_seconds(*step.finished) : std::nullopt;
    stored[{step.phase, step.label}] =
        started && finished ? std::optional(*finished - *started) : std::nullopt;
    if (finished && (!last_end || *finished > *last_end)) last_end = finished;
  }
  const std::vector<db::EventRecord> all_events = store.events(session_id);
  // Wall time since this run (or its latest resume) started, homing and prompts included.
  if (const auto start = run_start(s, all_events)) {
    const std::optional<double> end =
        live.running ? std::optional(now_seconds())
                     : (all_events.empty() ? last_end : iso8601_seconds(all_events.back().time));
    if (end) live.elapsed_s = std::max(0.0, *end - *start);
  }

  if (const auto plan = stored_plan(s)) {
    double done_estimate_s = 0, done_measured_s = 0, left_estimate_s = 0;
    for (const auto& phase : plan->phases) {
      for (const auto& step : phase.steps) {
        ++live.planned_steps;
        const auto found = stored.find({phase.phase.name, step.target.label});
        if (found == stored.end()) {
          left_estimate_s += step.estimate.total_s();
          if (!live.next)
            live.next = LiveStep{
                phase.phase.name,
                step.target.label,
                {step.commanded.phi_deg, step.commanded.gamma_deg, step.commanded.theta_deg}};
        } else if (found->second) {
          done_estimate_s += step.estimate.total_s();
          done_measured_s += *found->second;
        }
      }
    }
    if (done_estimate_s > 0) {
      // The plan's estimate does not know the simulator's time scale or the retries: the
      // steps so far say how the run keeps to it, as on the console (scaled_estimate_s).
      const double since_last =
          live.running && last_end ? std::max(0.0, now_seconds() - *last_end) : 0.0;
      live.eta_s = std::max(
          0.0, procedures::scaled_estimate_s(left_estimate_s, done_measured_s, done_estimate_s) -
                   since_last);
    }
  }

  if (!steps.empty()) {
    // Plan order is the order steps were stored in (ids grow as they are written).
    const auto last = std::max_element(steps.begin(), steps.end(),
                                       [](const auto& a, const auto& b) { return a.id < b.id; });
    live.last_step = *last;
    std::vector<db::Sample> samples = store.samples(last->id);
    if (samples.size() > kLiveSamples)
      samples.erase(samples.begin(), samples.end() - static_cast<std::ptrdiff_t>(kLiveSamples));
    live.last_samples = std::move(samples);
  }
  std::vector<db::EventRecord> events = all_events;
  if (events.size() > kLiveEvents)
    events.erase(events.begin(), events.end() - static_cast<std::ptrdiff_t>(kLiveEvents));
  live.events = std::move(events);
  live.coverage_svg = coverage_svg(steps);
  if (const auto drift = session_drift_timeline(store, s, &steps))
    live.drift_svg = drift_timeline_svg(*drift);
  return live;
}

json live_run_json(const LiveRun& live) {
  json samples = json::array();
  for (const auto& x : live.last_samples)
    samples.push_back(
        {{"t_s", x.t_s}, {"field_nT", {x.field_nT.x(), x.field_nT.y(), x.field_nT.z()}}});
  json events = json::array();
  for (const auto& e : live.events)
    events.push_back({{"id", e.id}, {"time", e.time}, {"kind", e.kind}, {"message", e.message}});
  json next = nullptr;
  if (live.next)
    next = {{"phase", live.next->phase},
            {"label", live.next->label},
            {"commanded_deg",
             {live.next->commanded.phi_deg, live.next->commanded.gamma_deg,
              live.next->commanded.theta_deg}},
            {"commanded_text", angles_text(live.next->commanded, live.axes)}};
  return {
      {"session", session_json(live.summary)},
      {"running", live.running},
      {"planned_steps", live.planned_steps},
      {"stored_steps", live.summary.steps},
      {"completed_steps", live.summary.steps_completed},
      {"elapsed_s", number_or_null(live.elapsed_s)},
      {"eta_s", number_or_null(live.eta_s)},
      // As the console prints them (duration_text): the page shows these.
      {"elapsed_text", text_or_null(live.elapsed_s)},
      {"eta_text", text_or_null(live.eta_s)},
      {"next", next},
      {"last_step", live.last_step ? step_json(*live.last_step) : json(nullptr)},
      {"last_commanded_text",
       live.last_step ? json(angles_text(live.last_step->commanded, live.axes)) : json(nullptr)},
      {"last_samples", samples},
      {"events", events},
      {"coverage_svg", live.coverage_svg},
      {"drift_svg", live.drift_svg}};
}

}  // namespace rig::app
