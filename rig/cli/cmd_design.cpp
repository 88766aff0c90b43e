// rig design --model M (--target b=0.5nT,A=50ppm | --minutes N) [--test N] [--name NAME]
// -o PROC.toml: writes the procedure that reaches the target in the least rig time (or the
// least uncertainty within the minutes), and prints its plan's time and prediction.
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "plan_text.h"
#include "rig/app/common/profiles.h"
#include "rig/app/design/design.h"
#include "version.h"

namespace rig::cli {

namespace {

int run_design(const GlobalOptions& global, const app::DesignChoice& choice) {
  const drivers::RigProfile profile = app::load_rig_profile(global.rig());
  const app::DesignedProcedure designed = app::design_procedure(choice, profile, kVersion);
  const bool to_stdout = choice.output.empty() || choice.output == "-";
  if (!to_stdout) app::write_design(designed, choice.output);
  if (global.json) {
    nlohmann::json out = app::design_json(designed, choice.output);
    if (to_stdout) out["text"] = designed.text;
    print_json(out);
    return 0;
  }
  if (to_stdout) {
    std::cout << designed.text;
    return 0;
  }
  const procedures::Plan& plan = *designed.validation.outcome.plan;
  std::cout << "wrote " << choice.output.string() << ": " << plan.design.fit_attitudes
            << " fit and " << plan.design.test_attitudes << " test attitudes, "
            << designed.validation.procedure.sampling.samples_per_attitude
            << " samples each, on rig " << plan.profile_name
            << "\nphase order: " << designed.design.order_reason << "\ntotal: " << times(plan.total)
            << '\n';
  print_prediction(std::cout, plan);
  return 0;
}

}  // namespace

void register_design(Commands& commands) {
  auto choice = std::make_shared<app::DesignChoice>();
  auto output = std::make_shared<std::string>();
  CLI::App* cmd =
      add_command(commands, "design",
                  "Write the procedure that reaches a target uncertainty in the least rig time");
  cmd->add_option("--model", choice->model, "affine (default), scalar or attitude");
  cmd->add_option("--target", choice->target,
                  "Standard errors to reach: b=<nT>nT and/or A=<ppm>ppm (M for scalar), e.g. "
                  "b=0.5nT,A=50ppm");
  cmd->add_option("--minutes", choice->minutes,
                  "Instead of --target: the least uncertainty within this many rig minutes");
  cmd->add_option("--test", choice->test_attitudes,
                  "Held-out test attitudes, covering directions the fit set does not (default 2)");
  cmd->add_option("--name", choice->name, "The procedure's name (default: design-MODEL)");
  cmd->add_option("-o,--output", *output, "Procedure file to write (default: stdout)");
  cmd->callback([&commands, choice, output] {
    choice->output = *output;
    commands.selected = [&commands, choice] { return run_design(commands.global, *choice); };
  });
}

}  // namespace rig::cli
