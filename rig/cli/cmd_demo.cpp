// rig demo: a whole calibration against the simulator, start to report, in one command.
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "rig/drivers/simulator.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig/app/rig_options.h"
#include "rig/app/run_support.h"
#include "rig/app/shipped_files.h"
#include "version.h"

namespace rig::cli {

namespace {

struct DemoArgs {
  double speed = 25.0;
  std::uint64_t seed = 1;
  std::string procedure;
};

// A database in a fresh temporary directory, removed afterwards, unless --db or $RIG_DB.
class DemoDatabase {
 public:
  explicit DemoDatabase(const GlobalOptions& global) {
    if (global.db_explicit) {
      path_ = global.db_path;
      return;
    }
    std::string pattern = (std::filesystem::temp_directory_path() / "rig-demo-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory");
    dir_ = pattern;
    path_ = dir_ / "rig.db";
  }
  ~DemoDatabase() {
    std::error_code ignored;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ignored);
  }
  DemoDatabase(const DemoDatabase&) = delete;
  DemoDatabase& operator=(const DemoDatabase&) = delete;
  const std::filesystem::path& path() const { return path_; }
  bool kept() const { return dir_.empty(); }

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
};

int run_demo(const GlobalOptions& global, const DemoArgs& args) {
  drivers::SimOptions sim_options;
  sim_options.profile = load_rig_profile(global);
  sim_options.port = 0;
  sim_options.speed = args.speed;
  sim_options.seed = args.seed;
  drivers::Simulator sim(sim_options);
  sim.start();

  drivers::RigProfile profile = sim_options.profile;
  drivers::apply_endpoint(profile, sim.host() + ":" + std::to_string(sim.port()));
  const auto procedure_file =
      args.procedure.empty() ? shipped_procedure("paper.toml") : std::filesystem::path(args.procedure);
  const procedures::Procedure procedure = procedures::load_procedure(procedure_file);
  const procedures::Plan plan = procedures::plan(procedure, profile);

  DemoDatabase database(global);
  db::Store store(database.path());
  db::NewSession session;
  session.source = "run";
  session.sensor = "simulated";
  session.operator_name = "rig demo";
  session.notes = "rig demo against the simulator on " + sim.host() + ":" + std::to_string(sim.port());
  session.rig_profile = profile.text;
  session.procedure = procedure.text;
  session.source_file = procedure_file.string();
  session.host = host_name();
  session.tool_version = kVersion;
  const int64_t id = store.create_session(session);
  std::cerr << "rig demo: simulator on " << sim.host() << ':' << sim.port() << " at " << args.speed
            << "x, procedure " << procedure_file.string() << ", "
            << procedures::format_duration(plan.total.total_s()) << " of rig time estimated\n";

  GlobalOptions demo_global = global;
  demo_global.db_path = database.path().string();
  const int status = execute_run(demo_global, store, id, procedure, plan, profile,
                                 {/*unattended=*/true, args.speed});
  sim.stop();
  if (database.kept()) std::cerr << "session " << id << " kept in " << database.path() << '\n';
  return status;
}

}  // namespace

void register_demo(Commands& commands) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = commands.app.add_subcommand(
      "demo", "A whole paired calibration against the simulator, start to report");
  cmd->add_option("--speed", args->speed, "Simulated seconds per real second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the simulator's noise")->capture_default_str();
  cmd->add_option("--procedure", args->procedure, "Procedure (default: the paper's 8 + 5)")
      ->check(CLI::ExistingFile);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_demo(commands.global, *args); };
  });
}

}  // namespace rig::cli
