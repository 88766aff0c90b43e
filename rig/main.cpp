// rig: magnetometer calibration on a three-axis turntable. Wires the commands and prints.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>

#include "command.h"
#include "exit_codes.h"
#include "version.h"

namespace {

std::string default_db_path() {
  const char* env = std::getenv("RIG_DB");
  return env && *env ? env : "rig.db";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rig::cli;
  CLI::App app{"rig: calibrate three-axis magnetometers on a three-axis turntable", "rig"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("rig ") + kVersion);

  GlobalOptions global;
  global.db_path = default_db_path();
  app.add_option("--db", global.db_path, "SQLite database (default ./rig.db or $RIG_DB)");
  app.add_flag("--json", global.json, "Print one JSON object on stdout");

  Commands commands{app, global, {}};
  register_import(commands);
  register_sessions(commands);
  register_show(commands);
  register_fit(commands);
  register_report(commands);
  register_export(commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints help, version, or the usage error
    return status == 0 ? kExitOk : kExitBadInput;
  }
  try {
    return commands.selected ? commands.selected() : kExitOk;
  } catch (...) {
    return report_current_exception();
  }
}
