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
  app.add_option("--rig", global.rig_profile, "Rig profile (TOML; default: the shipped profile)");
  app.add_option("--endpoint", global.endpoint, "Modbus TCP HOST:PORT, overriding the profile's");

  Commands commands{app, global, {}};
  register_import(commands);
  register_sessions(commands);
  register_show(commands);
  register_fit(commands);
  register_report(commands);
  register_export(commands);
  register_validate(commands);
  register_sim(commands);
  register_probe(commands);
  register_move(commands);
  register_run(commands);
  register_resume(commands);
  register_demo(commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints help, version, or the usage error
    return status == 0 ? kExitOk : kExitBadInput;
  }
  try {
    const char* env_db = std::getenv("RIG_DB");
    global.db_explicit = app.count("--db") > 0 || (env_db && *env_db);
    return commands.selected ? commands.selected() : kExitOk;
  } catch (...) {
    return report_current_exception();
  }
}
