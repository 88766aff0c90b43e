#include "rig/app/run/demo.h"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "rig/app/common/shipped_files.h"
#include "rig/app/common/store_access.h"
#include "rig/drivers/simulator.h"

namespace rig::app {

namespace {

// A fresh temporary directory, removed with everything in it (the database, its WAL files).
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "rig-demo-XXXXXX").string();
    if (!mkdtemp(pattern.data()))
      throw std::runtime_error("cannot create a temporary directory in " +
                               std::filesystem::temp_directory_path().string() + ": " +
                               std::strerror(errno));
    path_ = pattern;
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string format_speed(double speed) {
  std::string text = std::to_string(speed);
  text.erase(text.find_last_not_of('0') + 1);
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

DemoResult run_demo(const DemoRequest& request, const procedures::StopRequest& stop,
                    RunObserver& observer) {
  drivers::SimOptions sim_options;
  sim_options.profile = load_rig_profile(request.rig);
  sim_options.port = 0;
  sim_options.speed = request.speed;
  sim_options.seed = request.seed;
  drivers::Simulator sim(sim_options);
  sim.start();
  const std::string endpoint = sim.host() + ":" + std::to_string(sim.port());

  drivers::RigProfile profile = sim_options.profile;
  drivers::apply_endpoint(profile, endpoint);
  const std::filesystem::path procedure_file =
      request.procedure.empty() ? shipped_procedure("paper.toml") : request.procedure;
  const RunPlan run = plan_run(procedure_file, profile);

  // Declared before the store: the store closes before its directory goes.
  std::optional<TemporaryDirectory> temporary;
  if (request.database.empty()) temporary.emplace();
  const std::filesystem::path database =
      temporary ? temporary->path() / "rig.db" : request.database;
  db::Store store = open_store(database, StoreAccess::kCreate);
  SessionInfo info;
  info.sensor = "simulated";
  info.operator_name = "rig demo";
  info.notes = "rig demo against the simulator on " + endpoint;
  info.source_file = procedure_file.string();
  info.tool_version = request.tool_version;
  DemoResult result;
  result.session_id = create_run_session(store, run, info);
  observer.note("rig demo: simulator on " + endpoint + " at " + format_speed(request.speed) +
                "x serving profile " + sim_options.profile.source.string() + ", procedure " + procedure_file.string() + ", " +
                procedures::format_duration(run.plan.total.total_s()) +
                " of rig time estimated");

  procedures::UnattendedOperator unattended;
  result.run = execute_run(store, result.session_id, run, {true, request.speed}, unattended,
                           stop, observer);
  sim.stop();
  if (!temporary) result.kept = database;
  return result;
}

}  // namespace rig::app
