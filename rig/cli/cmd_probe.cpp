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
  bool noise = false;
};

// The Allan deviation per axis and the profile lines it gives (issue 27).
void print_noise(std::ostream& out, const app::ProbeResult& p) {
  const char* names[] = {"x", "y", "z"};
  out << "noise at rest, Allan deviation (nT) by samples averaged:\n";
  for (std::size_t k = 0; k < 3; ++k) {
    out << "  " << names[k] << ":";
    for (const auto& point : p.allan[k])
      out << " " << point.samples << ":" << fixed(point.deviation, 3);
    out << '\n';
  }
  if (p.allan[0].empty()) {
    out << "  (too few samples: give --samples 1000 or more)\n";
    return;
  }
  const auto row = [&](auto value) {
    return "[" + fixed(value(0), 3) + ", " + fixed(value(1), 3) + ", " + fixed(value(2), 3) + "]";
  };
  out << "for the profile's [magnetometer] (rig validate predicts from them):\n"
      << "noise_nT = " << row([&](std::size_t k) { return p.noise[k].white; }) << '\n';
  bool floor = false;
  for (const auto& n : p.noise) floor = floor || n.floor_samples > 0;
  if (floor)
    out << "averaging_floor_nT = " << row([&](std::size_t k) { return p.noise[k].floor; }) << '\n';
  else
    out << "# no averaging floor within " << p.allan[0].back().samples
        << " samples: the deviation still falls there\n";
}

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
  if (p.reference) {
    std::cout << "reference magnetometer: "
              << app::counted(static_cast<long long>(p.reference->readings.size()), "reading")
              << '\n';
    for (std::size_t k = 0; k < 3; ++k) {
      std::cout << "  " << names[k] << std::setw(12) << fixed(p.reference->mean_nT[k], 1)
                << " nT  +- " << fixed(p.reference->stddev_nT[k], 2) << " nT\n";
    }
    std::cout << "  |F|" << std::setw(10) << fixed(p.reference->total_mean_nT, 1) << " nT\n";
  }
  if (p.chamber) {
    std::cout << "chamber " << fixed(p.chamber->measured_c, 2) << " C (setpoint "
              << fixed(p.chamber->setpoint_c, 2) << " C)\n";
  }
  for (const auto& [name, on] : p.fixture) {
    std::cout << "fixture " << name << ": " << (on ? "on" : "off") << '\n';
  }
  if (args.noise) print_noise(std::cout, p);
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
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--noise", args->noise,
                "Measure the noise model at rest: the Allan deviation per axis, and the profile's "
                "noise_nT and averaging_floor_nT (take 1000 samples or more)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_probe(commands.global, *args); };
  });
}

}  // namespace rig::cli
