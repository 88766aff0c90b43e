// rig stop | rig home [--timeout S] | rig reset: the turntable after an e-stop or a fault.
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/run/turntable_actions.h"
#include "run_output.h"
#include "turntable_text.h"

namespace rig::cli {

namespace {

int print_status(const GlobalOptions& global, const char* done,
                 const drivers::TurntableStatus& status) {
  if (global.json) {
    print_json(app::turntable_status_json(status));
  } else {
    std::cerr << "rig: " << done << '\n';
    print_turntable(std::cout, status);
  }
  return 0;
}

}  // namespace

void register_table(Commands& commands) {
  CLI::App* stop = add_command(commands, "stop", "Stop every axis of the turntable");
  stop->callback([&commands] {
    commands.selected = [&commands] {
      const GlobalOptions& g = commands.global;
      return print_status(g, "stopped", app::stop_turntable(app::load_rig_profile(g.rig())));
    };
  });

  auto timeout_s = std::make_shared<double>(120.0);
  CLI::App* home = add_command(commands, "home", "Enable the turntable and home every axis");
  home->add_option("--timeout", *timeout_s, "Seconds to wait for the axes to home")
      ->check(positive_number())
      ->capture_default_str();
  home->callback([&commands, timeout_s] {
    commands.selected = [&commands, timeout_s] {
      const GlobalOptions& g = commands.global;
      const auto timeout = std::chrono::milliseconds(static_cast<long long>(*timeout_s * 1e3));
      StopOnSignals signals;
      const auto homed = app::home_turntable(
          app::load_rig_profile(g.rig()), timeout, signals.request(),
          [](const std::string& note) { std::cerr << "rig home: " << note << '\n'; });
      if (!homed) {
        std::cerr << "rig home: " << signals.request().reason() << "; the turntable was stopped\n";
        return signals.exit_status();
      }
      return print_status(g, "homed", *homed);
    };
  });

  CLI::App* reset = add_command(commands, "reset",
                                "Clear a turntable fault and enable the drives (after an e-stop "
                                "is released)");
  reset->callback([&commands] {
    commands.selected = [&commands] {
      const GlobalOptions& g = commands.global;
      return print_status(g, "fault cleared", app::reset_turntable(app::load_rig_profile(g.rig())));
    };
  });
}

}  // namespace rig::cli
