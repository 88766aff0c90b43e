// rig probe: first contact with a rig. Turntable status and position, a few magnetometer
// readings and their noise, the fixture outputs. Moves nothing.
#include <iomanip>
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/profiles.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/run/probe.h"
#include "turntable_text.h"

namespace rig::cli {

namespace {

struct ProbeArgs {
  int samples = 10;
};

int run_probe(const GlobalOptions& global, const ProbeArgs& args) {
  const app::ProbeResult p = app::probe_rig(app::load_rig_profile(global.rig()), args.samples);
  if (global.json) {
    print_json(app::probe_json(p));
    return 0;
  }
  std::cout << "rig " << p.rig << "\n";
  print_turntable(std::cout, p.turntable);
  std::cout << "status read from:\n";
  for (const auto& f : p.status_sources) std::cout << "  " << f.flag << ": " << f.source << '\n';
  std::cout << "magnetometer: "
            << app::counted(static_cast<long long>(p.readings.size()), "reading") << '\n';
  const char* names[] = {"x", "y", "z"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::cout << "  " << names[k] << std::setw(12) << fixed(p.mean_nT[k], 1) << " nT  +- "
              << fixed(p.stddev_nT[k], 2) << " nT\n";
  }
  std::cout << "  |F|" << std::setw(10) << fixed(p.total_mean_nT, 1) << " nT\n";
  if (!p.readings.empty() && p.readings.back().temperature_c) {
    std::cout << "  temperature " << fixed(*p.readings.back().temperature_c, 2) << " C\n";
  }
  for (const auto& [name, on] : p.fixture) {
    std::cout << "fixture " << name << ": " << (on ? "on" : "off") << '\n';
  }
  return 0;
}

}  // namespace

void register_probe(Commands& commands) {
  auto args = std::make_shared<ProbeArgs>();
  CLI::App* cmd = add_command(
      commands, "probe",
      "Connect to the rig: turntable status, a few magnetometer readings and their noise");
  cmd->add_option("--samples", args->samples, "Magnetometer readings to take")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_probe(commands.global, *args); };
  });
}

}  // namespace rig::cli
