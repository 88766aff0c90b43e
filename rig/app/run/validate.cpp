#include "rig/app/run/validate.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "rig/app/common/shipped_files.h"
#include "rig/procedures/procedure_draft.h"

namespace rig::app {

nlohmann::json diagnostics_json(const std::vector<procedures::Diagnostic>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& d : list)
    out.push_back({{"file", d.file}, {"line", d.line}, {"message", d.message}});
  return out;
}

namespace {

nlohmann::json to_json(const drivers::Attitude& a) {
  return {{"phi_deg", a.phi_deg}, {"gamma_deg", a.gamma_deg}, {"theta_deg", a.theta_deg}};
}

nlohmann::json to_json(const procedures::TimeEstimate& t) {
  return {{"move_s", t.move_s}, {"settle_s", t.settle_s}, {"sample_s", t.sample_s},
          {"soak_s", t.soak_s}, {"switch_s", t.switch_s}, {"total_s", t.total_s()}};
}

nlohmann::json phase_json(const procedures::PhasePlan& p) {
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    const procedures::PlanStep& s = p.steps[k];
    nlohmann::json step = to_json(s.target.attitude);
    step["index"] = k + 1;
    step["label"] = s.target.label;
    step["set"] = std::string(solver::to_string(s.target.set));
    step["line"] = s.target.line;
    step["commanded"] = to_json(s.commanded);
    step["estimate"] = to_json(s.estimate);
    steps.push_back(std::move(step));
  }
  nlohmann::json fixture = nlohmann::json::object();
  for (const auto& [name, on] : p.phase.fixture_outputs) fixture[name] = on;
  return {{"name", p.phase.name},
          {"fixture", fixture},
          {"prompt", p.phase.prompt ? nlohmann::json(*p.phase.prompt) : nlohmann::json()},
          {"start", to_json(p.start)},
          {"steps", steps},
          {"estimate", to_json(p.total)},
          {"as_written_move_s", p.as_written_move_s}};
}

nlohmann::json prediction_json(const PredictedUncertainty& p) {
  nlohmann::json figures = nlohmann::json::array();
  for (const PredictedFigure& f : p.figures)
    figures.push_back({{"name", f.name}, {"std_error", f.std_error}, {"unit", f.unit}});
  return {{"standard_errors", figures},
          {"test_after_rms_nT",
           p.test_after_rms_nT ? nlohmann::json(*p.test_after_rms_nT) : nlohmann::json(nullptr)},
          {"rig_minutes", p.rig_minutes},
          {"worst_offset_nT", p.worst_offset_nT},
          {"worst_matrix_ppm", p.worst_matrix_ppm},
          {"offset_merit_nT_sqrt_min", p.offset_merit},
          {"matrix_merit_ppm_sqrt_min", p.matrix_merit},
          {"basis", p.basis}};
}

nlohmann::json plan_json(const procedures::Procedure& procedure, const procedures::PlanOutcome& o,
                         const std::string& profile_name) {
  nlohmann::json out{{"ok", o.errors.empty()},
                     {"procedure", {{"name", procedure.name}, {"file", procedure.source.string()}}},
                     {"rig", profile_name},
                     {"errors", diagnostics_json(o.errors)},
                     {"warnings", diagnostics_json(o.warnings)}};
  if (!o.plan) return out;
  const procedures::Plan& plan = *o.plan;
  out["ordering"] =
      plan.ordering == procedures::Ordering::kShortestTime ? "shortest-time" : "as-written";
  out["order"] = procedures::to_string(plan.phase_order);
  out["model"] = std::string(solver::to_string(procedure.fit.model));
  out["design"] = {{"fit_attitudes", plan.design.fit_attitudes},
                   {"test_attitudes", plan.design.test_attitudes},
                   {"distinct_fit_attitudes", plan.design.distinct_fit},
                   {"required_fit_attitudes", plan.design.required_fit},
                   {"condition_number", plan.design.condition_number}};
  const std::optional<PredictedUncertainty> predicted = predicted_uncertainty(plan);
  out["prediction"] = predicted ? prediction_json(*predicted) : nlohmann::json(nullptr);
  out["phases"] = nlohmann::json::array();
  for (const auto& phase : plan.phases) out["phases"].push_back(phase_json(phase));
  out["estimate"] = to_json(plan.total);
  if (const auto& r = plan.revisits) {
    out["revisits"] = {{"label", r->label},
                       {"every", r->every},
                       {"visits", r->visits},
                       {"estimate", to_json(r->time)}};
  }
  if (const auto& b = plan.batch_sampling) {
    out["batch_sampling"] = {{"sensors", b->sensors},
                             {"modbus_requests", b->modbus_requests},
                             {"serial_line_sensors", b->serial_line_sensors},
                             {"read_s", b->read_s},
                             {"tick_s", b->tick_s},
                             {"window_s", b->window_s},
                             {"sampling_s", b->sampling_s}};
  }
  return out;
}

}  // namespace

std::optional<PredictedUncertainty> predicted_uncertainty(const procedures::Plan& plan) {
  constexpr double kPpm = 1e6;
  if (!plan.design.prediction) return std::nullopt;
  const solver::Prediction& p = *plan.design.prediction;
  PredictedUncertainty out;
  for (const solver::Parameter& q : p.parameters) {
    const bool offset = q.name.front() == 'b';
    out.figures.push_back(
        {q.name, offset ? q.std_error : q.std_error * kPpm, offset ? "nT" : "ppm"});
    double& worst = offset ? out.worst_offset_nT : out.worst_matrix_ppm;
    worst = std::max(worst, out.figures.back().std_error);
  }
  if (p.installation_angle_std_error_arcsec) {
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      out.figures.push_back({std::string("angle about ") + axes[k],
                             (*p.installation_angle_std_error_arcsec)(k), "arcsec"});
  }
  out.test_after_rms_nT = p.test_after_rms_nT;
  out.rig_minutes = plan.total.total_s() / 60.0;
  out.offset_merit = out.worst_offset_nT * std::sqrt(out.rig_minutes);
  out.matrix_merit = out.worst_matrix_ppm * std::sqrt(out.rig_minutes);
  out.basis = plan.design.prediction_basis;
  return out;
}

Validation validate_procedure(const std::filesystem::path& file,
                              const drivers::RigProfile& profile) {
  procedures::ProcedureDraft draft =
      procedures::load_procedure_draft(find_named_file(ShippedKind::kProcedure, file.string()));
  Validation v{std::move(draft.procedure), {}, profile.name};
  if (draft.problems.empty()) {
    v.outcome = procedures::check_plan(v.procedure, profile);
    return v;
  }
  // Every problem in one pass (docs/procedures.md, "all of them at once"): where the file has
  // phases and attitudes to plan, the limits are checked on what did parse, and their errors
  // follow the file's own. check_plan reports, it does not throw, for a procedure's problems.
  std::vector<procedures::Diagnostic> problems = std::move(draft.problems);
  const procedures::Procedure& p = v.procedure;
  if (!p.phases.empty() && (!p.attitudes.empty() || p.needs_profile())) {
    for (const auto& error : procedures::check_plan(p, profile).errors) {
      const bool said = std::any_of(problems.begin(), problems.end(), [&](const auto& d) {
        return d.line == error.line && d.message == error.message;
      });
      if (!said) problems.push_back(error);
    }
  }
  throw procedures::ProcedureError(std::move(problems));
}

nlohmann::json validation_json(const Validation& v) {
  return plan_json(v.procedure, v.outcome, v.profile_name);
}

}  // namespace rig::app
