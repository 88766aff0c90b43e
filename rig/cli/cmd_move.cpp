// rig move PHI GAMMA THETA: jog the turntable (limits enforced), wait for in-position.
// Enables and homes first when needed. A signal (Ctrl-C, SIGTERM, SIGHUP, SIGQUIT) stops the
// turntable and exits 128 + the signal.
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/profiles.h"
#include "rig/app/run/turntable_actions.h"
#include "run_output.h"

namespace rig::cli {

namespace {

struct MoveArgs {
  std::vector<double> angles;
  std::optional<double> rate;
  double timeout_s = 300.0;
};

int run_move(const GlobalOptions& global, const MoveArgs& args) {
  const drivers::RigProfile profile = app::load_rig_profile(global.rig());
  const drivers::Attitude target{args.angles[0], args.angles[1], args.angles[2]};
  drivers::Rates rates;
  if (args.rate) rates = {args.rate, args.rate, args.rate};
  StopOnSignals signals;
  const auto done = app::move_turntable(
      profile, target, rates, std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1e3)),
      signals.request(), [](const std::string& note) { std::cerr << "rig move: " << note << '\n'; });
  if (!done) {
    std::cerr << "rig move: " << signals.request().reason() << "; the turntable was stopped\n";
    return signals.exit_status();
  }
  const drivers::Attitude m = done->measured();
  if (global.json) {
    print_json({{"target_deg", {target.phi_deg, target.gamma_deg, target.theta_deg}},
                {"measured_deg", {m.phi_deg, m.gamma_deg, m.theta_deg}},
                {"in_position", true}});
  } else {
    std::cout << "in position: phi " << fixed(m.phi_deg, 3) << "  gamma " << fixed(m.gamma_deg, 3)
              << "  theta " << fixed(m.theta_deg, 3) << " deg\n";
  }
  return 0;
}

}  // namespace

void register_move(Commands& commands) {
  auto args = std::make_shared<MoveArgs>();
  CLI::App* cmd = add_command(commands,
      "move", "Move the turntable to PHI GAMMA THETA (degrees) and wait for in-position");
  cmd->add_option("angles", args->angles, "PHI GAMMA THETA in degrees")->required()->expected(3);
  cmd->add_option("--rate", args->rate, "Rate for every axis, deg/s (default: each axis' maximum)");
  cmd->add_option("--timeout", args->timeout_s, "Seconds to wait for in-position")
      ->check(positive_number())
      ->capture_default_str();
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_move(commands.global, *args); };
  });
}

}  // namespace rig::cli
