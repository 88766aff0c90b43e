#include "command.h"

namespace rig::cli {

void add_global_options(CLI::App& app, GlobalOptions& global) {
  constexpr const char* kGroup = "Global options";
  app.add_option("--db", global.db_path, "SQLite database (default ./rig.db or $RIG_DB)")
      ->each([&global](const std::string&) { global.db_explicit = true; })
      ->group(kGroup);
  app.add_flag("--json", global.json, "Print one JSON object on stdout (errors too)")->group(kGroup);
  app.add_option("--rig", global.rig_profile, "Rig profile (TOML; default: the shipped profile)")
      ->group(kGroup);
  app.add_option("--endpoint", global.endpoint, "Modbus TCP HOST:PORT, overriding the profile's")
      ->group(kGroup);
}

CLI::App* add_command(Commands& commands, const std::string& name, const std::string& about) {
  CLI::App* cmd = commands.app.add_subcommand(name, about);
  add_global_options(*cmd, commands.global);
  return cmd;
}

}  // namespace rig::cli
