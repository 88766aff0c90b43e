// rig validate PROC [--rig PROFILE]: checks a procedure against a rig profile before anything
// moves and prints the plan: phases, attitudes in run order, estimated times. Exit 2 on any
// error (every one is printed with its file and line).
#include <iostream>
#include <memory>

#include "command.h"
#include "exit_codes.h"
#include "output.h"
#include "plan_text.h"
#include "rig/app/common/profiles.h"
#include "rig/app/run/validate.h"
#include "rig/procedures/plan.h"
#include "table.h"

namespace rig::cli {

std::string times(const procedures::TimeEstimate& t) {
  return "moves " + procedures::format_duration(t.move_s) + ", settling " +
         procedures::format_duration(t.settle_s) + ", sampling " +
         procedures::format_duration(t.sample_s) +
         (t.soak_s > 0 ? ", soaking " + procedures::format_duration(t.soak_s) : "") +
         (t.switch_s > 0 ? ", fixture switching " + procedures::format_duration(t.switch_s) : "") +
         ": " + procedures::format_duration(t.total_s());
}

namespace {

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

}  // namespace

void print_prediction(std::ostream& out, const procedures::Plan& plan) {
  const std::optional<app::PredictedUncertainty> p = app::predicted_uncertainty(plan);
  if (!p) {
    out << "predicted uncertainty: none (the profile's [magnetometer] has no noise_nT)\n";
    return;
  }
  out << "\npredicted standard errors (" << p->basis << "):\n";
  for (const char* unit : {"nT", "ppm", "arcsec"}) {
    std::string line;
    for (const app::PredictedFigure& f : p->figures)
      if (f.unit == unit) line += (line.empty() ? "" : ", ") + f.name + " " + fixed(f.std_error, 3);
    if (!line.empty()) out << "  " << unit << ": " << line << '\n';
  }
  if (p->test_after_rms_nT)
    out << "  test after RMS " << fixed(*p->test_after_rms_nT, 2) << " nT\n";
  out << "  figure of merit over " << fixed(p->rig_minutes, 1)
      << " rig minutes: " << fixed(p->offset_merit, 3) << " nT sqrt(min) (worst b "
      << fixed(p->worst_offset_nT, 3) << " nT), " << fixed(p->matrix_merit, 1)
      << " ppm sqrt(min) (worst entry " << fixed(p->worst_matrix_ppm, 1) << " ppm)\n";
}

namespace {

void print_plan(std::ostream& out, const procedures::Procedure& procedure,
                const procedures::Plan& plan) {
  out << "procedure " << plan.procedure_name << " (" << plan.procedure_file << ") on rig "
      << plan.profile_name << '\n';
  out << "ordering "
      << (plan.ordering == procedures::Ordering::kShortestTime ? "shortest-time" : "as-written")
      << (plan.phase_order == procedures::PhaseOrder::kPerAttitude
              ? ", order per-attitude (every phase at each attitude: one tour)"
              : "")
      << "; model " << solver::to_string(procedure.fit.model) << ": " << plan.design.fit_attitudes
      << " fit attitudes (" << plan.design.distinct_fit << " distinct, at least "
      << plan.design.required_fit << " needed), " << plan.design.test_attitudes
      << " test; condition number " << fixed(plan.design.condition_number, 1) << '\n';
  for (const auto& phase : plan.phases) print_phase(out, phase);
  if (plan.temperature) {
    std::string points;
    for (double t : plan.temperature->points_c)
      points += (points.empty() ? "" : ", ") + fixed(t, 1);
    out << "\ntemperature points " << points << " C: every phase at each, after a soak within "
        << fixed(plan.soak.within_c, 2) << " C for " << fixed(plan.soak.hold.count() / 60.0, 1)
        << " min (chamber and sensor; ramp and lags from the rig profile's [chamber])\n";
  }
  if (const auto& r = plan.revisits) {
    out << "\nrevisits of '" << r->label << "' every " << r->every << " steps, for the lab field's "
        << "drift: " << r->visits << " steps (labelled " << r->label << "~revisitN), "
        << times(r->time) << '\n';
  }
  if (const auto& b = plan.batch_sampling) {
    out << "\nbatch: " << b->sensors << " magnetometers read each sample in " << b->modbus_requests
        << (b->modbus_requests == 1 ? " request" : " requests");
    if (b->serial_line_sensors) out << " (and " << b->serial_line_sensors << " serial-line)";
    out << ", about " << fixed(b->read_s * 1000.0, 1) << " ms of " << fixed(b->tick_s * 1000.0, 1)
        << " ms between samples; a step's sampling " << fixed(b->sampling_s, 2) << " s (window "
        << fixed(b->window_s, 2) << " s)\n";
  }
  out << "\ntotal: " << times(plan.total) << '\n';
  print_prediction(out, plan);
}

int run_validate(const GlobalOptions& global, const std::string& path) {
  const drivers::RigProfile profile = app::load_rig_profile(global.rig());
  app::Validation validation;
  try {
    validation = app::validate_procedure(path, profile);
  } catch (const procedures::ProcedureError& e) {
    if (global.json)
      print_json({{"ok", false},
                  {"errors", app::diagnostics_json(e.problems())},
                  {"warnings", nlohmann::json::array()}});
    for (const auto& d : e.problems()) std::cerr << "rig: " << d.to_string() << '\n';
    return kExitBadInput;
  }
  const procedures::PlanOutcome& outcome = validation.outcome;
  if (global.json)
    print_json(app::validation_json(validation));
  else if (outcome.plan)
    print_plan(std::cout, validation.procedure, *outcome.plan);
  for (const auto& d : outcome.errors) std::cerr << "rig: " << d.to_string() << '\n';
  for (const auto& d : outcome.warnings) std::cerr << "rig: warning: " << d.to_string() << '\n';
  return outcome.errors.empty() ? kExitOk : kExitBadInput;
}

}  // namespace

void register_validate(Commands& commands) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd =
      add_command(commands, "validate",
                  "Check a procedure against a rig profile and print its plan and estimated time");
  cmd->add_option("procedure", *path, "Procedure file (TOML)")->required();
  cmd->callback([&commands, path] {
    commands.selected = [&commands, path] { return run_validate(commands.global, *path); };
  });
}

}  // namespace rig::cli
