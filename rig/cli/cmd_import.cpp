// rig import FILE.csv [--sensor SERIAL] [--notes TEXT] [--max-field-nT X] [--max-angle-deg Y]
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <utility>

#include "command.h"
#include "output.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/run/import.h"
#include "version.h"

namespace rig::cli {

namespace {

struct ImportArgs {
  std::string file;
  std::string sensor;
  std::string notes;
  db::CsvLimits limits;
};

int run_import(const GlobalOptions& global, const ImportArgs& args) {
  for (const auto& [name, limit] : {std::pair{"--max-field-nT", args.limits.max_field_nT},
                                    std::pair{"--max-angle-deg", args.limits.max_angle_deg}}) {
    if (!(std::isfinite(limit) && limit > 0))
      throw std::invalid_argument(std::string(name) + " must be a finite number above 0");
  }
  app::ImportRequest request;
  request.file = args.file;
  request.database = global.db_path;
  if (!args.sensor.empty()) request.sensor = args.sensor;
  if (!args.notes.empty()) request.notes = args.notes;
  request.limits = args.limits;
  request.tool_version = kVersion;
  const db::ImportResult result = app::import_session(request);
  if (global.json) {
    print_json({{"session", result.session_id}, {"readings", result.readings}});
  } else {
    std::cerr << "imported " << app::counted(result.readings, "reading") << " from " << args.file
              << " as session " << result.session_id << '\n';
    std::cout << result.session_id << '\n';
  }
  return 0;
}

}  // namespace

void register_import(Commands& commands) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = add_command(commands, "import", "Import a CSV of paired readings as a session");
  cmd->add_option("file", args->file,
                  "CSV: label,set,phi_deg,gamma_deg,theta_deg,ref_x|ref_total,...")
      ->required();
  cmd->add_option("--sensor", args->sensor, "Serial number of the sensor");
  cmd->add_option("--notes", args->notes, "Free text stored with the session");
  cmd->add_option("--max-field-nT", args->limits.max_field_nT,
                  "Refuse field values beyond +-this (default 1e7 nT)");
  cmd->add_option("--max-angle-deg", args->limits.max_angle_deg,
                  "Refuse angles beyond +-this (default 3600 degrees)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_import(commands.global, *args); };
  });
}

}  // namespace rig::cli
