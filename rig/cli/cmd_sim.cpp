// rig sim: the simulated rig behind a Modbus TCP server on 127.0.0.1.
#include <algorithm>
#include <csignal>
#include <iostream>
#include <memory>
#include <vector>

#include "command.h"
#include "rig/app/common/profiles.h"
#include "rig/drivers/simulator.h"

namespace rig::cli {

namespace {

struct SimArgs {
  std::string truth;
  int port = 1502;
  double speed = 1.0;
  std::uint64_t seed = 1;
  std::vector<double> attitude_offset_deg;  // empty: the truth's
  std::vector<std::string> faults;
  int status_refresh_ms = 0;
  bool wrap_continuous = false;
  std::string command_log;
  drivers::LabDriftOptions drift;
  std::vector<std::string> disturbances;
  drivers::ReferenceTruth reference;
};

drivers::Simulator* g_running = nullptr;  // for the signal handler only

void on_stop_signal(int) {
  if (g_running) g_running->request_stop();  // async-signal-safe: one write() to a pipe
}

void print_served(const drivers::RigProfile& profile, std::ostream& out) {
  out << "serving rig profile '" << profile.name << "' (" << profile.source.string() << ")\n";
  for (const drivers::Register* r : profile.all_registers()) {
    out << "  " << drivers::to_string(r->table) << ' ' << r->address << ' ';
    // A coil or discrete input is one bit: no type or order.
    if (r->table == drivers::Table::kHolding || r->table == drivers::Table::kInput) {
      out << drivers::to_string(r->format.type) << ' ' << drivers::to_string(r->format.order)
          << ' ';
    }
    out << ' ' << r->name << '\n';
  }
  for (const auto& [name, coil] : profile.fixture.outputs) {
    out << "  coil " << coil << "  fixture.outputs." << name << '\n';
  }
}

int run_sim(const GlobalOptions& global, const SimArgs& args) {
  drivers::SimOptions options;
  options.profile = app::load_rig_profile(global.rig());
  if (!args.truth.empty()) options.truth = drivers::load_truth(args.truth);
  if (!(args.speed > 0.0)) throw std::invalid_argument("--speed must be positive");
  options.port = args.port;
  options.speed = args.speed;
  options.seed = args.seed;
  for (const auto& f : args.faults) options.faults.push_back(drivers::parse_fault(f));
  options.status_refresh = std::chrono::milliseconds(args.status_refresh_ms);
  options.wrap_continuous = args.wrap_continuous;
  options.command_log = args.command_log;
  options.drift = args.drift;
  for (const auto& d : args.disturbances)
    options.drift.disturbances.push_back(drivers::parse_disturbance(d));
  options.reference = args.reference;
  if (!args.attitude_offset_deg.empty())
    std::copy(args.attitude_offset_deg.begin(), args.attitude_offset_deg.end(),
              options.truth.attitude_offset_deg.begin());
  // The device's own doings (its watchdog tripping) are log lines: stderr, one each.
  options.on_event = [](const std::string& event) {
    std::cerr << "rig sim: " << event << std::endl;
  };

  drivers::Simulator sim(std::move(options));
  g_running = &sim;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  // The ready line tests wait for: one line, flushed before anything else.
  std::cout << "listening " << sim.host() << ':' << sim.port() << std::endl;
  print_served(sim.profile(), std::cout);
  // Magnetometers on a port of their own (issue 29).
  for (std::size_t i = 0; i < sim.profile().magnetometers.size(); ++i) {
    if (const auto port = sim.slot_port(i))
      std::cout << "  magnetometer " << sim.profile().magnetometers[i].name << " listening "
                << sim.host() << ':' << *port << '\n';
  }
  std::cout.flush();
  sim.run();
  g_running = nullptr;
  std::cerr << "rig sim: stopped after " << sim.requests_served() << " requests\n";
  return 0;
}

}  // namespace

void register_sim(Commands& commands) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd =
      add_command(commands, "sim",
                  "Simulated turntable and magnetometer behind a Modbus TCP server on 127.0.0.1");
  cmd->add_option("--truth", args->truth,
                  "Magnetic truth (TOML): lab field, sensor errors, carrier");
  cmd->add_option("--port", args->port, "TCP port; 0 picks a free one")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--speed", args->speed, "Simulated seconds per real second")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the noise")->capture_default_str();
  cmd->add_option("--fault", args->faults,
                  "Inject a fault: KIND[=VALUE][@N|@SECONDSs][xCOUNT], KIND = delay, drop, "
                  "exception, close, fault, estop, stuck[=AXIS], short[=AXIS] (repeatable)");
  cmd->add_option("--attitude-offset", args->attitude_offset_deg,
                  "The sensor sits at the reported angles plus PHI,GAMMA,THETA degrees (an "
                  "attitude error the noise model does not have; default: the truth's, 0,0,0)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--drift-walk", args->drift.walk_nt_per_sqrt_min,
                  "The lab field drifts: a seeded random walk, NT_PER_SQRT_MIN per axis")
      ->check(CLI::Range(0.0, 1e4));
  cmd->add_option("--drift-diurnal", args->drift.diurnal_nt,
                  "The lab field drifts: a daily sinusoid of amplitude NT (seeded phase)")
      ->check(CLI::Range(0.0, 1e5));
  cmd->add_option("--disturbance", args->disturbances,
                  "A step in the lab field, T0:DURATION:DX,DY,DZ (simulated seconds, nT; "
                  "repeatable)");
  cmd->add_option("--reference-noise", args->reference.noise_nt,
                  "Noise of the reference magnetometer served on the profile's "
                  "[reference_magnetometer] registers, nT per axis")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e4));
  cmd->add_option("--reference-gradient", args->reference.gradient,
                  "The drift at the reference over the drift at the table")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--status-refresh-ms", args->status_refresh_ms,
                  "Refresh the turntable's status registers only every N real ms, as a "
                  "controller's cycle does (0: at every request)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  cmd->add_flag("--wrap-continuous", args->wrap_continuous,
                "Report continuous axes in [0, 360) instead of unwrapped");
  cmd->add_option("--command-log", args->command_log,
                  "Append one line per write to the turntable's command register to FILE: "
                  "\"<real seconds since start> <command name or code>\", flushed each line");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_sim(commands.global, *args); };
  });
}

}  // namespace rig::cli
