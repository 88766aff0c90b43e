#include "rig/app/review/sessions.h"

#include <charconv>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/app/common/text_escape.h"
#include "rig/db/set_aside_blocks.h"
#include "rig/solver/fit.h"

namespace rig::app {

namespace {

using nlohmann::json;

// From the counts the store keeps with each session: no step is read, no fit parsed.
SessionSummary summarize(const db::Store& store, db::SessionRecord record) {
  SessionSummary s;
  s.steps = record.steps;
  s.steps_completed = record.steps_completed;
  s.readings = record.field_readings;
  s.pairs = record.readings;
  if (record.latest_fit) {
    s.latest_fit = record.latest_fit;
    s.latest_fit_model = std::string(solver::to_string(*record.latest_fit_model));
    if (record.latest_fit_model != solver::Model::kOrthogonality)
      s.latest_fit_after_rms_nT = record.latest_fit_after_rms_nT;
  }
  s.fits = session_fits(store, record);
  s.tags = store.tags(record.id);
  s.record = std::move(record);
  return s;
}

json optional_json(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

}  // namespace

json step_json(const db::StepRecord& step) {
  auto vec = [](const std::optional<solver::Vec3>& v) {
    return v ? json::array({v->x(), v->y(), v->z()}) : json(nullptr);
  };
  // An imported reading's steps have no row of their own (schema v6): their id is null.
  json out = {{"id", step.id != 0 ? json(step.id) : json(nullptr)},
              {"phase", step.phase},
              {"index", step.index},
              {"label", step.label},
              {"set", solver::to_string(step.set)},
              {"commanded_deg",
               {step.commanded.phi_deg, step.commanded.gamma_deg, step.commanded.theta_deg}},
              {"mean_nT", vec(step.mean_nT)},
              {"stddev_nT", vec(step.stddev_nT)},
              {"total_nT", step.total_nT ? json(*step.total_nT) : json(nullptr)},
              {"samples", step.sample_count},
              {"status", db::to_string(step.status)},
              {"unstable", step.unstable}};
  if (step.chamber_C) out["chamber_C"] = *step.chamber_C;  // issue 31: at a temperature point
  return out;
}

std::vector<SessionSummary> list_sessions(const db::Store& store) {
  std::vector<SessionSummary> out;
  for (auto& record : store.sessions()) out.push_back(summarize(store, std::move(record)));
  return out;
}

int64_t find_session(const db::Store& store, const std::string& text) {
  if (db::is_uuid(text)) {
    if (const auto id = store.session_id_by_uuid(text)) return *id;
    throw db::NotFound("no session with UUID " + text + " in " + store.database_path().string());
  }
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size())
    throw std::invalid_argument("session '" + text +
                                "': expected a session id (a number) or its "
                                "UUID (rig sessions --json lists both)");
  return id;
}

SessionSummary session_summary(const db::Store& store, int64_t session_id) {
  return summarize(store, store.session(session_id));
}

SessionSummary session_summary(const db::Store& store, db::SessionRecord record) {
  return summarize(store, std::move(record));
}

std::vector<int> unstable_attempts(const std::vector<db::StepRecord>& steps,
                                   const std::vector<db::EventRecord>& events) {
  std::vector<int> attempts(steps.size(), 0);
  // ISO-8601 UTC strings of one format sort as times.
  for (const auto& e : events) {
    if (e.kind != "unstable") continue;
    std::optional<std::size_t> owner;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto& finished = steps[i].finished;
      if (finished && *finished <= e.time && (!owner || *steps[*owner].finished < *finished))
        owner = i;
    }
    if (owner) ++attempts[*owner];
  }
  return attempts;
}

void visit_session_steps(const db::Store& store, int64_t session_id, const StepPage& page,
                         const std::function<void(const db::StepRecord&)>& visit) {
  store.visit_steps(session_id, page.offset, page.limit, visit);
}

SessionDetail show_session(const db::Store& store, int64_t session_id, const StepPage& page) {
  SessionDetail detail;
  detail.summary = session_summary(store, session_id);
  visit_session_steps(store, session_id, page,
                      [&detail](const db::StepRecord& step) { detail.steps.push_back(step); });
  return detail;
}

SetAsideCount set_aside_count(const db::Store& store, int64_t session_id) {
  SetAsideCount count;
  for (const db::SetAsideRecord& r : db::set_aside_blocks(store, session_id)) {
    ++count.blocks;
    count.samples += r.samples;
  }
  return count;
}

std::string set_aside_text(const SetAsideCount& count) {
  if (count.blocks == 0) return {};
  return counted(count.samples, "sample") + " in " + counted(count.blocks, "block") +
         " set aside (taken again as unstable or not at rest, or cut short by a stop or a "
         "fault): kept in the session, used by no fit";
}

json session_json(const SessionSummary& summary) {
  const db::SessionRecord& s = summary.record;
  json origin = nullptr;  // where a session of the central store was pushed from
  if (s.origin)
    origin = {{"host", s.origin->host},
              {"database", s.origin->path},
              {"id", s.origin->id},
              {"content_sha256", s.origin->content_sha256}};
  return {
      {"id", s.id},
      {"uuid", s.uuid},
      {"origin", origin},
      {"created", s.created},
      {"source", s.source},
      {"sensor", optional_json(s.sensor)},
      {"operator", optional_json(s.operator_name)},
      {"notes", optional_json(s.notes)},
      {"source_file", optional_json(s.source_file)},
      {"source_sha256", optional_json(s.source_sha256)},
      {"status", db::to_string(s.status)},
      {"status_reason", optional_json(s.status_reason)},
      {"tool_version", s.tool_version},
      {"steps", summary.steps},
      {"steps_completed", summary.steps_completed},
      {"readings", summary.readings},
      {"pairs", summary.pairs},
      {"latest_fit", summary.latest_fit ? json(*summary.latest_fit) : json(nullptr)},
      {"latest_fit_model", optional_json(summary.latest_fit_model)},
      {"fit", fit_brief_json(summary.fits.fit)},  // the accepted fit, else the latest
      {"newer_candidate", fit_brief_json(summary.fits.newer_candidate)},
      {"tags", summary.tags},
      {"latest_fit_after_rms_nT",
       summary.latest_fit_after_rms_nT ? json(*summary.latest_fit_after_rms_nT) : json(nullptr)}};
}

json session_detail_json(const SessionDetail& detail) {
  json out = session_json(detail.summary);
  json steps = json::array();
  for (const auto& step : detail.steps) steps.push_back(step_json(step));
  out["steps"] = steps;
  return out;
}

}  // namespace rig::app
