// rig run PROC [--sensor SERIAL] [--operator NAME] [--yes]; rig resume ID [--force]
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig_options.h"
#include "run_support.h"
#include "version.h"

namespace rig::cli {

namespace {

struct RunArgs {
  std::string procedure;
  std::string sensor;
  std::string operator_name;
  bool yes = false;
  double time_scale = 1.0;
};

int run_run(const GlobalOptions& global, const RunArgs& args) {
  // Everything is checked before the database or the rig is touched.
  const drivers::RigProfile profile = load_rig_profile(global);
  const procedures::Procedure procedure = procedures::load_procedure(args.procedure);
  const procedures::Plan plan = procedures::plan(procedure, profile);
  require_operator(plan, args.yes);
  check_rig_reachable(profile);  // an unreachable rig leaves no session behind

  db::Store store(global.db_path);
  db::NewSession session;
  session.source = "run";
  if (!args.sensor.empty()) session.sensor = args.sensor;
  if (!args.operator_name.empty()) session.operator_name = args.operator_name;
  session.rig_profile = profile.text;
  session.procedure = procedure.text;
  session.source_file = args.procedure;
  session.host = host_name();
  session.tool_version = kVersion;
  const int64_t id = store.create_session(session);
  std::cerr << "session " << id << ": " << plan.procedure_name << " on " << profile.name << ", "
            << procedures::format_duration(plan.total.total_s()) << " estimated\n";
  return execute_run(global, store, id, procedure, plan, profile, {args.yes, args.time_scale});
}

struct ResumeArgs {
  int64_t session = 0;
  bool force = false;
  bool yes = false;
  double time_scale = 1.0;
};

// The lines of `now` that differ from `then`, for the refusal message.
std::string difference(const std::string& then, const std::string& now) {
  std::istringstream a(then), b(now);
  std::string line_a, line_b, out;
  for (int line = 1; a.good() || b.good(); ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) break;
    if (!more_a) line_a.clear();
    if (!more_b) line_b.clear();
    if (line_a != line_b)
      out += "\n  line " + std::to_string(line) + ": was '" + line_a + "', now '" + line_b + "'";
  }
  return out;
}

int run_resume(const GlobalOptions& global, const ResumeArgs& args) {
  db::Store store(global.db_path);
  const db::SessionRecord session = store.session(args.session);
  if (session.source != "run" || !session.procedure || !session.rig_profile)
    throw std::invalid_argument("session " + std::to_string(session.id) +
                                " was not run on a rig: nothing to resume");
  if (session.status == db::SessionStatus::kCompleted)
    throw std::invalid_argument("session " + std::to_string(session.id) + " is already completed");
  if (session.status == db::SessionStatus::kRunning) {
    if (driven_by_live_process(store, session.id) && !args.force)
      throw std::invalid_argument("session " + std::to_string(session.id) +
                                  " is being run by a live process on this host; stop it first "
                                  "(or pass --force)");
    std::cerr << "rig: session " << session.id
              << " was left running (the process died?): resuming it\n";
  }

  const drivers::RigProfile profile = load_rig_profile(global);
  if (profile.text != *session.rig_profile && !args.force)
    throw std::invalid_argument("the rig profile differs from the one session " +
                                std::to_string(session.id) + " ran with (pass --force to resume anyway):" +
                                difference(*session.rig_profile, profile.text));
  const std::string source = "session " + std::to_string(session.id) + " procedure";
  const procedures::Procedure procedure = procedures::parse_procedure(*session.procedure, source);
  const procedures::Plan plan = procedures::plan(procedure, profile);
  store.add_event(session.id, "resumed", "resumed on " + host_name());
  return execute_run(global, store, session.id, procedure, plan, profile,
                     {args.yes, args.time_scale});
}

void add_time_scale(CLI::App* cmd, double& time_scale) {
  cmd->add_option("--time-scale", time_scale,
                  "Divide the engine's waits by this (the simulator's --speed)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace

void register_run(Commands& commands) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = commands.app.add_subcommand("run", "Run a calibration procedure on the rig");
  cmd->add_option("procedure", args->procedure, "Procedure file (TOML)")->required();
  cmd->add_option("--sensor", args->sensor, "Serial number of the sensor");
  cmd->add_option("--operator", args->operator_name, "Who runs it");
  cmd->add_flag("--yes", args->yes, "Unattended: confirm every operator prompt");
  add_time_scale(cmd, args->time_scale);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_run(commands.global, *args); };
  });
}

void register_resume(Commands& commands) {
  auto args = std::make_shared<ResumeArgs>();
  CLI::App* cmd = commands.app.add_subcommand("resume", "Continue an interrupted run");
  cmd->add_option("id", args->session, "Session id")->required();
  cmd->add_flag("--force", args->force,
                "Resume even though the rig profile changed or another process seems to run it");
  cmd->add_flag("--yes", args->yes, "Unattended: confirm every operator prompt");
  add_time_scale(cmd, args->time_scale);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_resume(commands.global, *args); };
  });
}

}  // namespace rig::cli
