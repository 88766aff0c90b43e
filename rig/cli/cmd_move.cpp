// rig move PHI GAMMA THETA: jog the turntable (limits enforced), wait for in-position.
// Enables and homes first when needed. Ctrl-C stops the turntable and exits 130.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "command.h"
#include "exit_codes.h"
#include "output.h"
#include "rig/drivers/errors.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/app/profiles.h"

namespace rig::cli {

namespace {

struct MoveArgs {
  std::vector<double> angles;
  std::optional<double> rate;
  double timeout_s = 300.0;
};

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

// Polls until done(status); stops the turntable on fault, timeout or Ctrl-C.
template <typename Done>
std::optional<drivers::TurntableStatus> wait(drivers::Turntable& t, double timeout_s,
                                             const char* what, Done done) {
  const auto deadline =
      drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                  std::chrono::duration<double>(timeout_s));
  for (;;) {
    if (g_interrupted) {
      t.stop();
      return std::nullopt;
    }
    const drivers::TurntableStatus s = t.status();
    if (s.fault || s.estop) {
      t.stop();
      throw drivers::DeviceFault(
          "turntable", what,
          s.estop ? drivers::DeviceFault::Kind::kEmergencyStop : drivers::DeviceFault::Kind::kFault,
          s.fault_code);
    }
    try {
      if (done(s)) return s;
    } catch (const drivers::DeviceError&) {  // a move stopped off target
      t.stop();
      throw;
    }
    if (drivers::Clock::now() > deadline) {
      t.stop();
      throw drivers::DeviceError("turntable", what, std::nullopt,
                                 "timed out; measured phi " + fixed(s.axes[0].position_deg, 3) +
                                     "  gamma " + fixed(s.axes[1].position_deg, 3) + "  theta " +
                                     fixed(s.axes[2].position_deg, 3) + " deg");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int run_move(const GlobalOptions& global, const MoveArgs& args) {
  const drivers::RigProfile profile = app::load_rig_profile(global.rig());
  const drivers::Attitude target{args.angles[0], args.angles[1], args.angles[2]};
  drivers::Rates rates;
  if (args.rate) rates = {args.rate, args.rate, args.rate};
  // Refused before connecting: nothing moves, nothing is written.
  drivers::check_move(profile.turntable.limits, target, rates);

  drivers::ModbusTurntable turntable(profile);
  turntable.connect();
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  drivers::TurntableStatus s = turntable.status();
  if (!s.enabled && !s.fault && !s.estop) turntable.enable();
  if (!s.all_homed()) {
    std::cerr << "rig move: homing\n";
    turntable.home();
    if (!wait(turntable, args.timeout_s, "home", [](const drivers::TurntableStatus& st) {
          return st.all_homed() && !st.any_moving();
        }))
      return kExitInterrupted;
  }
  std::cerr << "rig move: moving to " << target.phi_deg << ", " << target.gamma_deg << ", "
            << target.theta_deg << " deg\n";
  turntable.move_to(target, rates);
  // Done when the table says in position and its measured angles are on the target.
  drivers::MoveCheck check(turntable.limits(), turntable.timing(), target);
  const auto done = wait(turntable, args.timeout_s, "move_to", [&](const drivers::TurntableStatus& st) {
    return check.done(st, drivers::Clock::now());
  });
  if (!done) return kExitInterrupted;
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
      ->capture_default_str();
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_move(commands.global, *args); };
  });
}

}  // namespace rig::cli
