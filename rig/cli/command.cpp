#include "command.h"

#include <cmath>

#include "rig/app/review/sessions.h"

namespace rig::cli {

void add_global_options(CLI::App& app, GlobalOptions& global) {
  constexpr const char* kGroup = "Global options";
  app.add_option("--db", global.db_path,
                 "SQLite database file, or the central store postgresql://... (default ./rig.db or "
                 "$RIG_DB)")
      ->each([&global](const std::string&) { global.db_explicit = true; })
      ->group(kGroup);
  app.add_flag("--json", global.json, "Print one JSON object on stdout (errors too)")
      ->group(kGroup);
  app.add_option("--rig", global.rig_profile, "Rig profile (TOML; default: the shipped profile)")
      ->group(kGroup);
  app.add_option("--endpoint", global.endpoint, "Modbus TCP HOST:PORT, overriding the profile's")
      ->group(kGroup);
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "expected a number, not '" + text + "'";
        }
        if (used != text.size() || !std::isfinite(value))
          return "expected a number, not '" + text + "'";
        if (!(value > 0)) return "must be > 0, not " + text;
        return {};
      },
      "> 0");
}

CLI::App* add_command(Commands& commands, const std::string& name, const std::string& about) {
  CLI::App* cmd = commands.app.add_subcommand(name, about);
  add_global_options(*cmd, commands.global);
  return cmd;
}

int64_t SessionArg::in(const db::Store& store) const { return app::find_session(store, text); }

}  // namespace rig::cli
