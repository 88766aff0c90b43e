// rig demo: a whole calibration against the simulator, start to report, in one command.
#include <iostream>
#include <memory>

#include "command.h"
#include "rig/app/run/demo.h"
#include "run_output.h"
#include "version.h"

namespace rig::cli {

namespace {

int run_demo(const GlobalOptions& global, const app::DemoRequest& args) {
  app::DemoRequest request = args;
  request.rig = global.rig();
  if (global.db_explicit) request.database = global.db_path;
  request.tool_version = kVersion;
  ProgressPrinter printer(stderr);
  StopOnSignals signals;
  const app::DemoResult result = app::run_demo(request, signals.request(), printer);
  printer.finish();
  // The simulator is gone with the demo: an interrupted demo is not resumed, it is run again.
  const int status = finish_run(global, result.session_id, result.run, signals, "");
  if (result.kept) std::cerr << "session " << result.session_id << " kept in " << *result.kept << '\n';
  return status;
}

}  // namespace

void register_demo(Commands& commands) {
  auto args = std::make_shared<app::DemoRequest>();
  CLI::App* cmd =
      add_command(commands, "demo", "A whole paired calibration against the simulator, start to report");
  cmd->add_option("--speed", args->speed, "Simulated seconds per real second")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the simulator's noise")->capture_default_str();
  cmd->add_option("--procedure", args->procedure, "Procedure (default: the paper's 8 + 5)")
      ->check(CLI::ExistingFile);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_demo(commands.global, *args); };
  });
}

}  // namespace rig::cli
