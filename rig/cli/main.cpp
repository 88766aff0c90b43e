// rig: magnetometer calibration on a three-axis turntable. Wires the commands and prints.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "exit_codes.h"
#include "suggest.h"
#include "version.h"

namespace {

std::string default_db_path() {
  const char* env = std::getenv("RIG_DB");
  return env && *env ? env : "rig.db";
}

// What the arguments ask before CLI11 sees them: --json (so that even a usage error is JSON)
// and the first word that is not an option, the subcommand.
struct FirstLook {
  bool json = false;
  std::string command;
};

FirstLook first_look(int argc, char** argv) {
  FirstLook look;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json") look.json = true;
    if (arg == "--db" || arg == "--rig" || arg == "--endpoint") {
      ++i;  // its value
    } else if (look.command.empty() && !arg.empty() && arg[0] != '-') {
      look.command = arg;
    }
  }
  return look;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rig::cli;
  // A reader that goes away (`rig demo | head`) makes writes fail instead of killing rig, so
  // that it still stops the turntable, and the demo removes its temporary folder.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"rig: calibrate three-axis magnetometers on a three-axis turntable", "rig"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("rig ") + kVersion);
  app.footer("Run `rig help COMMAND` or `rig COMMAND --help` for a command's options.");

  GlobalOptions global;
  global.db_path = default_db_path();
  add_global_options(app, global);

  Commands commands{app, global, {}};
  register_import(commands);
  register_sessions(commands);
  register_show(commands);
  register_fit(commands);
  register_fits(commands);
  register_accept(commands);
  register_batch(commands);
  register_report(commands);
  register_export(commands);
  register_certificate(commands);
  register_validate(commands);
  register_design(commands);
  register_sim(commands);
  register_probe(commands);
  register_move(commands);
  register_table(commands);
  register_run(commands);
  register_resume(commands);
  register_demo(commands);
  register_serve(commands);
  register_tag(commands);
  register_note(commands);
  register_sensor(commands);
  register_delete(commands);
  register_push(commands);
  register_help(commands);

  const FirstLook look = first_look(argc, argv);
  set_json_errors(look.json);
  if (!look.command.empty() && !find_subcommand(app, look.command))
    return fail(kExitBadInput, unknown_subcommand_message(app, look.command));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 says only that an argument was not expected; a mistyped option gets its name.
    std::string hints;
    if (dynamic_cast<const CLI::ExtrasError*>(&e))
      hints =
          unknown_option_hints(app, look.command, std::vector<std::string>(argv + 1, argv + argc));
    if (!look.json) {
      app.exit(e);  // the usage error, with a pointer to --help
      std::istringstream lines(hints);
      for (std::string line; std::getline(lines, line);) std::cerr << "rig: " << line << '\n';
      return kExitBadInput;
    }
    std::string message = e.what();  // in JSON, one line: the hints after it, "; " between
    for (std::size_t from = 0, to; (to = hints.find('\n', from)) != std::string::npos;
         from = to + 1)
      message += "; " + hints.substr(from, to - from);
    return fail(kExitBadInput, message);
  }
  try {
    const char* env_db = std::getenv("RIG_DB");
    if (env_db && *env_db) global.db_explicit = true;
    return commands.selected ? commands.selected() : kExitOk;
  } catch (...) {
    return report_current_exception();
  }
}
