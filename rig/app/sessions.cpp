#include "rig/app/sessions.h"

#include <nlohmann/json.hpp>

#include "rig/solver/fit.h"

namespace rig::app {

namespace {

using nlohmann::json;

SessionSummary summarize(const db::Store& store, db::SessionRecord record,
                         const std::vector<db::StepRecord>& steps) {
  SessionSummary s;
  s.steps = static_cast<int>(steps.size());
  for (const auto& step : steps) {
    if (step.status != db::StepStatus::kCompleted) continue;
    ++s.steps_completed;
    if (step.mean_nT || step.total_nT) ++s.readings;
  }
  s.pairs = record.readings;  // the store counts its reading pairs
  if (record.latest_fit) {
    const db::FitRecord fit = store.fit(record.id, record.latest_fit);
    s.latest_fit = fit.id;
    s.latest_fit_model = std::string(solver::to_string(fit.result.model));
    if (fit.result.model != solver::Model::kOrthogonality)
      s.latest_fit_after_rms_nT = record.latest_fit_after_rms_nT;
  }
  s.record = std::move(record);
  return s;
}

json optional_json(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

json step_json(const db::StepRecord& step) {
  auto vec = [](const std::optional<solver::Vec3>& v) {
    return v ? json::array({v->x(), v->y(), v->z()}) : json(nullptr);
  };
  return {{"id", step.id},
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
}

}  // namespace

std::vector<SessionSummary> list_sessions(const db::Store& store) {
  std::vector<SessionSummary> out;
  for (auto& record : store.sessions()) {
    const auto steps = store.steps(record.id);
    out.push_back(summarize(store, std::move(record), steps));
  }
  return out;
}

SessionDetail show_session(const db::Store& store, int64_t session_id) {
  SessionDetail detail;
  detail.steps = store.steps(session_id);
  detail.summary = summarize(store, store.session(session_id), detail.steps);
  return detail;
}

json session_json(const SessionSummary& summary) {
  const db::SessionRecord& s = summary.record;
  return {{"id", s.id},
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
          {"latest_fit_after_rms_nT", summary.latest_fit_after_rms_nT
                                          ? json(*summary.latest_fit_after_rms_nT)
                                          : json(nullptr)}};
}

json session_detail_json(const SessionDetail& detail) {
  json out = session_json(detail.summary);
  json steps = json::array();
  for (const auto& step : detail.steps) steps.push_back(step_json(step));
  out["steps"] = steps;
  return out;
}

}  // namespace rig::app
