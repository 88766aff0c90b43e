// rig export ID [--fit N] --format json|csv|c-header|ardupilot|px4 [-o FILE]
//   [--instance N] [--units nT|uT|mG|G|LSB [--lsb-per-unit X]] [--symbol-prefix P]
//   [--type float|double] [--orientation NAME] [--vehicle-id N]
// rig export --batch ID --format ... -o DIR/: one file per sensor of the batch
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/files.h"
#include "rig/app/export/batch_export.h"
#include "rig/app/export/export_request.h"

namespace rig::cli {

namespace {

struct ExportArgs {
  SessionArg session;
  app::ExportRequest request;
  std::string output;
  std::optional<int64_t> batch;
};

int run_batch_export(const GlobalOptions& global, const ExportArgs& args,
                     const app::ExportPlan& plan) {
  if (args.output.empty() || args.output == "-")
    throw std::invalid_argument("--batch writes one file per sensor: give -o DIR");
  if (args.request.fit) throw std::invalid_argument("--fit names one session's fit, not a batch's");
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const auto files = app::make_batch_export(store, *args.batch, args.request, plan);
  for (const auto& f : files) {
    for (const auto& w : f.warnings)
      std::cerr << "rig: warning: session " << f.session << ": " << w << '\n';
  }
  const auto written =
      app::write_batch_export(args.output, files, app::database_files(global.db_path));
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < files.size(); ++i) {
    list.push_back({{"session", files[i].session},
                    {"fit", files[i].fit},
                    {"file", written[i].string()},
                    {"warnings", files[i].warnings}});
    if (!global.json) std::cerr << "wrote " << written[i].string() << '\n';
  }
  if (global.json)
    print_json({{"batch", *args.batch}, {"format", args.request.format}, {"files", list}});
  return 0;
}

int run_export(const GlobalOptions& global, const ExportArgs& args) {
  const app::ExportPlan plan = app::plan_export(args.request);  // before the store: usage
  if (args.batch) return run_batch_export(global, args, plan);
  if (args.session.text.empty()) throw std::invalid_argument("give a session ID, or --batch ID");
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const int64_t session = args.session.in(store);
  const app::ExportFile file = app::make_export(store, session, args.request, plan);
  for (const auto& w : file.warnings) std::cerr << "rig: warning: " << w << '\n';
  const std::string& format = args.request.format;
  const std::string& text = file.text;
  const bool to_stdout = args.output.empty() || args.output == "-";
  if (!to_stdout)
    app::write_file_atomically(args.output, text, app::database_files(global.db_path));
  if (global.json && to_stdout && plan.format == app::ExportFormat::kJson) {
    std::cout << text;  // the contract is already one JSON object
  } else if (global.json) {
    // One JSON object on stdout: where the file went, or its text, and the name rig serve's
    // download gives it.
    nlohmann::json out = {{"session", file.session},
                          {"fit", file.fit},
                          {"format", format},
                          {"file_name", file.file_name},
                          {"warnings", file.warnings}};
    if (!to_stdout)
      out["output"] = args.output;
    else
      out["text"] = text;
    print_json(out);
  } else if (to_stdout) {
    std::cout << text;
  }
  if (!to_stdout)
    std::cerr << "wrote " << format << " of session " << file.session << " fit " << file.fit
              << " to " << args.output << '\n';
  return 0;
}

}  // namespace

void register_export(Commands& commands) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd =
      add_command(commands, "export", "Export a fit's correction for a deployed sensor");
  CLI::Option* id = cmd->add_option("id", args->session.text, kSessionHelp);
  cmd->add_option("--batch", args->batch,
                  "Every sensor of this batch, one file each in the -o directory, named by "
                  "serial (all or none: a sensor whose fit cannot go out stops the export)")
      ->excludes(id);
  cmd->add_option("--fit", args->request.fit,
                  "Fit id (default: the session's accepted fit; json: else its latest, with a "
                  "warning). A fit other than the accepted one needs --force, except for json");
  cmd->add_flag("--force", args->request.force,
                "Export a fit that is not the accepted one, or that failed its quality gates "
                "(the file says so)");
  cmd->add_option("--format", args->request.format,
                  "json, csv, c-header, ardupilot (Mission Planner / MAVProxy .param) or px4 "
                  "(QGroundControl .params)")
      ->required()
      ->check(CLI::IsMember({"json", "csv", "c-header", "ardupilot", "px4"}));
  cmd->add_option("-o,--output", args->output, "Output file (default: stdout)");
  cmd->add_option("--instance", args->request.instance,
                  "ardupilot: compass 1..3 (default 1: COMPASS_OFS_X; 2: COMPASS_OFS2_X); "
                  "px4: CAL_MAGn, n = 0..3 (default 0)");
  cmd->add_option("--units", args->request.units,
                  "c-header, csv: the units the firmware's raw readings are in, and the "
                  "correction's output (nT, uT, mG, G, or LSB with --lsb-per-unit; default nT)")
      ->check(CLI::IsMember({"nT", "uT", "mG", "G", "LSB"}));
  cmd->add_option("--lsb-per-unit", args->request.lsb_per_gauss,
                  "With --units LSB: the sensor's counts per gauss (LSB/G, its datasheet's "
                  "sensitivity, e.g. 1090)");
  cmd->add_option("--symbol-prefix", args->request.symbol_prefix,
                  "c-header: prefix of every symbol and of the include guard (default "
                  "rig_calibration_), so that two sensors' headers do not collide");
  cmd->add_option("--orientation", args->request.orientation,
                  "ardupilot: the rotation the vehicle applies before the calibration, an "
                  "ArduPilot Rotation name or number (NONE, YAW_90, ROLL_180, PITCH_270, ...; "
                  "default NONE), written as COMPASS_ORIENTn; the values are for that frame");
  cmd->add_option("--vehicle-id", args->request.vehicle_id,
                  "px4: the vehicle's MAVLink system id (default 1); QGroundControl refuses a "
                  "file saved for another id");
  cmd->add_option("--type", args->request.c_type, "c-header: float or double (default double)")
      ->check(CLI::IsMember({"float", "double"}));
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_export(commands.global, *args); };
  });
}

}  // namespace rig::cli
