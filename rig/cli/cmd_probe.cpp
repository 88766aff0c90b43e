// rig probe: first contact with a rig. Turntable status and position, a few magnetometer
// readings and their noise, the fixture outputs. Moves nothing.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/app/rig_options.h"

namespace rig::cli {

namespace {

struct ProbeArgs {
  int samples = 10;
};

struct Stats {
  std::array<double, 3> mean{};
  std::array<double, 3> stddev{};
  double total_mean = 0.0;
};

Stats statistics(const std::vector<drivers::MagnetometerReading>& readings) {
  Stats s;
  const double n = static_cast<double>(readings.size());
  for (const auto& r : readings) {
    for (std::size_t k = 0; k < 3; ++k) s.mean[k] += r.field_nt[k] / n;
    s.total_mean += std::hypot(r.field_nt[0], r.field_nt[1], r.field_nt[2]) / n;
  }
  for (const auto& r : readings) {
    for (std::size_t k = 0; k < 3; ++k) {
      s.stddev[k] += (r.field_nt[k] - s.mean[k]) * (r.field_nt[k] - s.mean[k]);
    }
  }
  for (auto& v : s.stddev) v = readings.size() > 1 ? std::sqrt(v / (n - 1.0)) : 0.0;
  return s;
}

int run_probe(const GlobalOptions& global, const ProbeArgs& args) {
  const drivers::RigProfile profile = load_rig_profile(global);
  auto turntable = drivers::make_turntable(profile);
  turntable->connect();
  const drivers::TurntableStatus status = turntable->status();

  auto magnetometer = drivers::make_magnetometer(profile);
  magnetometer->connect();
  std::vector<drivers::MagnetometerReading> readings;
  for (int i = 0; i < args.samples; ++i) readings.push_back(magnetometer->read());
  const Stats stats = statistics(readings);

  auto fixture = drivers::make_fixture(profile);
  std::vector<std::pair<std::string, bool>> outputs;
  for (const auto& name : fixture->outputs()) outputs.emplace_back(name, fixture->get(name));

  if (global.json) {
    nlohmann::json axes = nlohmann::json::array();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& a = status.axes[i];
      axes.push_back({{"axis", drivers::kAxisNames[i]},
                      {"position_deg", a.position_deg},
                      {"moving", a.moving},
                      {"in_position", a.in_position},
                      {"homed", a.homed},
                      {"limit", a.limit}});
    }
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& r : readings) {
      samples.push_back({{"field_nT", r.field_nt},
                         {"temperature_C", r.temperature_c ? nlohmann::json(*r.temperature_c)
                                                           : nlohmann::json(nullptr)}});
    }
    nlohmann::json fixture_json = nlohmann::json::object();
    for (const auto& [name, on] : outputs) fixture_json[name] = on;
    print_json({{"rig", profile.name},
                {"turntable",
                 {{"enabled", status.enabled},
                  {"fault", status.fault},
                  {"estop", status.estop},
                  {"fault_code", status.fault_code},
                  {"axes", axes}}},
                {"magnetometer",
                 {{"samples", samples},
                  {"mean_nT", stats.mean},
                  {"stddev_nT", stats.stddev},
                  {"total_mean_nT", stats.total_mean}}},
                {"fixture", fixture_json}});
    return 0;
  }
  std::cout << "rig " << profile.name << "\n"
            << "turntable: " << (status.enabled ? "enabled" : "disabled")
            << (status.fault ? ", FAULT (code " + std::to_string(status.fault_code) + ")" : "")
            << (status.estop ? ", EMERGENCY STOP" : "") << '\n';
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = status.axes[i];
    std::cout << "  " << std::left << std::setw(6) << drivers::kAxisNames[i] << std::right
              << std::setw(10) << fixed(a.position_deg, 3) << " deg" << (a.moving ? "  moving" : "")
              << (a.in_position ? "  in-position" : "") << (a.homed ? "  homed" : "  not-homed")
              << (a.limit ? "  LIMIT" : "") << '\n';
  }
  std::cout << "magnetometer: " << readings.size() << " readings\n";
  const char* names[] = {"x", "y", "z"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::cout << "  " << names[k] << std::setw(12) << fixed(stats.mean[k], 1) << " nT  +- "
              << fixed(stats.stddev[k], 2) << " nT\n";
  }
  std::cout << "  |F|" << std::setw(10) << fixed(stats.total_mean, 1) << " nT\n";
  if (!readings.empty() && readings.back().temperature_c) {
    std::cout << "  temperature " << fixed(*readings.back().temperature_c, 2) << " C\n";
  }
  for (const auto& [name, on] : outputs) {
    std::cout << "fixture " << name << ": " << (on ? "on" : "off") << '\n';
  }
  return 0;
}

}  // namespace

void register_probe(Commands& commands) {
  auto args = std::make_shared<ProbeArgs>();
  CLI::App* cmd = commands.app.add_subcommand(
      "probe", "Connect to the rig: turntable status, a few magnetometer readings and their noise");
  cmd->add_option("--samples", args->samples, "Magnetometer readings to take")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->fallthrough();  // --rig, --endpoint, --json also after the command name
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_probe(commands.global, *args); };
  });
}

}  // namespace rig::cli
