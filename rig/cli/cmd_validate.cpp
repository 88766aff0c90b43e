// rig validate PROC [--rig PROFILE]: checks a procedure against a rig profile before anything
// moves and prints the plan: phases, attitudes in run order, estimated times. Exit 2 on any
// error (every one is printed with its file and line).
#include <iostream>
#include <memory>

#include "command.h"
#include "exit_codes.h"
#include "output.h"
#include "rig/procedures/plan.h"
#include "rig/app/rig_options.h"
#include "table.h"

namespace rig::cli {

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

nlohmann::json to_json(const std::vector<procedures::Diagnostic>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& d : list)
    out.push_back({{"file", d.file}, {"line", d.line}, {"message", d.message}});
  return out;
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
                     {"errors", to_json(o.errors)},
                     {"warnings", to_json(o.warnings)}};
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

std::string times(const procedures::TimeEstimate& t) {
  return "moves " + procedures::format_duration(t.move_s) + ", settling " +
         procedures::format_duration(t.settle_s) + ", sampling " +
         procedures::format_duration(t.sample_s) + ": " + procedures::format_duration(t.total_s());
}

void print_phase(std::ostream& out, const procedures::PhasePlan& p) {
  out << "\nphase " << p.phase.name;
  for (const auto& [name, on] : p.phase.fixture_outputs)
    out << "  " << name << "=" << (on ? "on" : "off");
  out << '\n';
  if (p.phase.prompt) out << "  prompt: " << *p.phase.prompt << '\n';
  Table table({"#", "label", "set", "phi", "gamma", "theta", "move s", "settle s", "sample s"});
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    const procedures::PlanStep& s = p.steps[k];
    table.add({std::to_string(k + 1), s.target.label, std::string(solver::to_string(s.target.set)),
               fixed(s.target.attitude.phi_deg, 2), fixed(s.target.attitude.gamma_deg, 2),
               fixed(s.target.attitude.theta_deg, 2), fixed(s.estimate.move_s, 1),
               fixed(s.estimate.settle_s, 1), fixed(s.estimate.sample_s, 1)});
  }
  table.print(out);
  out << "  phase " << p.phase.name << ": " << times(p.total) << '\n';
}

void print_plan(std::ostream& out, const procedures::Procedure& procedure,
                const procedures::Plan& plan) {
  out << "procedure " << plan.procedure_name << " (" << plan.procedure_file << ") on rig "
      << plan.profile_name << '\n';
  out << "ordering "
      << (plan.ordering == procedures::Ordering::kShortestTime ? "shortest-time" : "as-written")
      << "; model " << solver::to_string(procedure.fit.model) << ": " << plan.design.fit_attitudes
      << " fit attitudes (" << plan.design.distinct_fit << " distinct, at least "
      << plan.design.required_fit << " needed), " << plan.design.test_attitudes
      << " test; condition number " << fixed(plan.design.condition_number, 1) << '\n';
  for (const auto& phase : plan.phases) print_phase(out, phase);
  out << "\ntotal: " << times(plan.total) << '\n';
}

int run_validate(const GlobalOptions& global, const std::string& path) {
  procedures::Procedure procedure;
  try {
    procedure = procedures::load_procedure(path);
  } catch (const procedures::ProcedureError& e) {
    if (global.json)
      print_json({{"ok", false},
                  {"errors", to_json(e.problems())},
                  {"warnings", nlohmann::json::array()}});
    for (const auto& d : e.problems()) std::cerr << "rig: " << d.to_string() << '\n';
    return kExitBadInput;
  }
  const drivers::RigProfile profile = load_rig_profile(global);
  const procedures::PlanOutcome outcome = procedures::check_plan(procedure, profile);
  if (global.json)
    print_json(plan_json(procedure, outcome, profile.name));
  else if (outcome.plan)
    print_plan(std::cout, procedure, *outcome.plan);
  for (const auto& d : outcome.errors) std::cerr << "rig: " << d.to_string() << '\n';
  for (const auto& d : outcome.warnings) std::cerr << "rig: warning: " << d.to_string() << '\n';
  return outcome.errors.empty() ? kExitOk : kExitBadInput;
}

}  // namespace

void register_validate(Commands& commands) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = commands.app.add_subcommand(
      "validate", "Check a procedure against a rig profile and print its plan and estimated time");
  cmd->add_option("procedure", *path, "Procedure file (TOML)")->required();
  cmd->fallthrough();  // --rig, --json also after the command name
  cmd->callback([&commands, path] {
    commands.selected = [&commands, path] { return run_validate(commands.global, *path); };
  });
}

}  // namespace rig::cli
