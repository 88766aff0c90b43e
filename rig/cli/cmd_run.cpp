// rig run PROC [--sensor SERIAL | --sensors SLOT=SERIAL,... | --sensors-file FILE]
//         [--operator NAME] [--yes]; rig resume ID [--force]
#include <iostream>
#include <memory>

#include "batch_run_output.h"
#include "command.h"
#include "output.h"
#include "rig/app/common/profiles.h"
#include "rig/app/common/store_access.h"
#include "rig/app/run/run.h"
#include "run_output.h"
#include "version.h"

namespace rig::cli {

namespace {

struct RunArgs {
  std::string procedure;
  std::string sensor;
  std::string sensors;       // a batch: slot=SERIAL,...
  std::string sensors_file;  // a batch: one slot=SERIAL a line
  std::string operator_name;
  bool yes = false;
  double time_scale = 1.0;
};

// A signal that came while the run was being prepared (issue 24: SIGTERM in the first half
// second killed rig by its default action): said, and 128 + the signal, with nothing made.
bool stopped_before_start(const StopOnSignals& signals) {
  if (!signals.request().stop_requested()) return false;
  std::cerr << "rig: " << signals.request().reason() << " before the run started\n";
  return true;
}

int run_run(const GlobalOptions& global, const RunArgs& args) {
  StopOnSignals signals;  // from the start: a signal while planning ends rig as during the run
  // Everything is checked before the database or the rig is touched.
  app::require_rig_store(global.db_path, "rig run");
  const app::RunPlan run = app::plan_run(args.procedure, app::load_rig_profile(global.rig()));
  app::require_operator(run.plan, args.yes || operator_present());
  std::vector<app::SensorAssignment> batch;
  if (!args.sensors.empty()) batch = app::parse_sensors(args.sensors, run.profile);
  if (!args.sensors_file.empty()) batch = app::load_sensors_file(args.sensors_file, run.profile);
  std::vector<std::string> slots;
  for (const auto& sensor : batch) slots.push_back(sensor.slot);
  app::check_rig_reachable(run.profile, slots);  // an unreachable rig leaves no session behind
  if (stopped_before_start(signals)) return signals.exit_status();

  db::Store store = open_store(global, app::StoreAccess::kCreate);
  app::SessionInfo info;
  info.sensor = args.sensor;
  info.operator_name = args.operator_name;
  info.source_file = args.procedure;
  info.tool_version = kVersion;
  if (!batch.empty())
    return run_batch(global, store, run, info, batch, args.yes, args.time_scale, signals);
  const int64_t id = app::create_run_session(store, run, info);
  std::cerr << "session " << id << ": " << run.plan.procedure_name << " on " << run.profile.name
            << ", " << procedures::format_duration(run.plan.total.total_s()) << " estimated\n";

  ProgressPrinter printer(stderr);
  TerminalOperator terminal(printer);
  const app::RunResult result = app::execute_run(store, id, run, {args.yes, args.time_scale, false},
                                                 terminal, signals.request(), printer);
  printer.finish();
  return finish_run(global, id, result, signals,
                    resume_command(global, id, args.time_scale, args.yes));
}

struct ResumeArgs {
  SessionArg session;
  bool force = false;
  bool yes = false;
  double time_scale = 1.0;
};

int run_resume(const GlobalOptions& global, const ResumeArgs& args) {
  StopOnSignals signals;
  app::require_rig_store(global.db_path, "rig resume");
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t given = args.session.in(store);
  // A batch's session resumes the whole batch, from the session that holds its lease.
  const std::optional<int64_t> batch = store.batch_of(given);
  const int64_t session = batch ? store.batch(*batch).members.front().session_id : given;
  ProgressPrinter printer(stderr);
  const app::RunPlan run =
      app::plan_resume(store, session, app::load_rig_profile(global.rig()), args.force, printer);
  app::require_operator(run.plan, args.yes || operator_present());
  // A batch's sensors still in it: one that dropped out is tried again by the run, and may drop
  // out again without holding up the others.
  std::vector<std::string> slots;
  if (batch) {
    for (const db::BatchMember& m : store.batch(*batch).members) {
      if (store.session(m.session_id).status != db::SessionStatus::kFailed) slots.push_back(m.slot);
    }
  }
  app::check_rig_reachable(run.profile, slots);
  if (stopped_before_start(signals)) return signals.exit_status();
  if (batch)
    return resume_batch(global, store, *batch, run, {args.yes, args.time_scale, args.force},
                        signals);
  TerminalOperator terminal(printer);
  const app::RunResult result =
      app::execute_run(store, session, run, {args.yes, args.time_scale, args.force}, terminal,
                       signals.request(), printer);
  printer.finish();
  return finish_run(global, session, result, signals,
                    resume_command(global, session, args.time_scale, args.yes));
}

void add_time_scale(CLI::App* cmd, double& time_scale) {
  cmd->add_option("--time-scale", time_scale,
                  "Divide the engine's waits by this (the simulator's --speed)")
      ->check(positive_number())
      ->capture_default_str();
}

}  // namespace

void register_run(Commands& commands) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = add_command(commands, "run", "Run a calibration procedure on the rig");
  cmd->add_option("procedure", args->procedure, "Procedure file (TOML)")->required();
  CLI::Option* one = cmd->add_option("--sensor", args->sensor, "Serial number of the sensor");
  CLI::Option* many = cmd->add_option(
      "--sensors", args->sensors,
      "A batch: SLOT=SERIAL,... for the rig profile's [[magnetometer]] slots, a session each");
  cmd->add_option("--sensors-file", args->sensors_file,
                  "A batch from a file: one SLOT=SERIAL a line ('#' comments)")
      ->excludes(one)
      ->excludes(many);
  many->excludes(one);
  cmd->add_option("--operator", args->operator_name, "Who runs it");
  cmd->add_flag("--yes", args->yes, "Unattended: confirm every operator prompt");
  add_time_scale(cmd, args->time_scale);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_run(commands.global, *args); };
  });
}

void register_resume(Commands& commands) {
  auto args = std::make_shared<ResumeArgs>();
  CLI::App* cmd = add_command(commands, "resume", "Continue an interrupted run");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_flag("--force", args->force,
                "Resume even though the rig profile changed, or take over the lease of a run on "
                "another host whose heartbeat stopped");
  cmd->add_flag("--yes", args->yes, "Unattended: confirm every operator prompt");
  add_time_scale(cmd, args->time_scale);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_resume(commands.global, *args); };
  });
}

}  // namespace rig::cli
