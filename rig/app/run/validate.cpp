#include "rig/app/run/validate.h"

#include <algorithm>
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
  return {{"move_s", t.move_s},
          {"settle_s", t.settle_s},
          {"sample_s", t.sample_s},
          {"total_s", t.total_s()}};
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
  out["model"] = std::string(solver::to_string(procedure.fit.model));
  out["design"] = {{"fit_attitudes", plan.design.fit_attitudes},
                   {"test_attitudes", plan.design.test_attitudes},
                   {"distinct_fit_attitudes", plan.design.distinct_fit},
                   {"required_fit_attitudes", plan.design.required_fit},
                   {"condition_number", plan.design.condition_number}};
  out["phases"] = nlohmann::json::array();
  for (const auto& phase : plan.phases) out["phases"].push_back(phase_json(phase));
  out["estimate"] = to_json(plan.total);
  return out;
}

}  // namespace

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
