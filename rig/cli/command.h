// How the `rig` command is put together: main() owns the CLI11 app and the global options;
// every command lives in its own file and registers itself with register_<name>(). A command's
// callback stores what to run in `Commands::selected`, so that main() runs it after parsing,
// inside the one place that turns exceptions into exit codes (exit_codes.h). A command parses,
// calls rig::app and prints; nothing else.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "rig/app/common/profiles.h"
#include "rig/db/store.h"

namespace rig::cli {

struct GlobalOptions {
  std::string db_path;       // --db, else $RIG_DB, else ./rig.db
  bool json = false;         // --json: one JSON object on stdout
  std::string rig_profile;   // --rig PROFILE (commands that talk to a rig)
  std::string endpoint;      // --endpoint HOST:PORT
  bool db_explicit = false;  // --db or $RIG_DB was given (rig demo keeps its session then)

  app::RigChoice rig() const { return {rig_profile, endpoint}; }
};

// A session as the command line names it: its id in the store it is read from, or its UUID,
// which is the same on the rig and in the central store (rig sessions --json shows it).
struct SessionArg {
  std::string text;
  int64_t in(const db::Store& store) const;  // db::NotFound, or std::invalid_argument
};
inline constexpr const char* kSessionHelp = "Session id, or its UUID";

struct Commands {
  CLI::App& app;
  GlobalOptions& global;
  std::function<int()> selected;
};

// The global options on `app` (the top level, or a subcommand: then they are accepted after its
// name and listed in its --help, as git and cargo do).
void add_global_options(CLI::App& app, GlobalOptions& global);

// Accepts a finite number > 0; says so ("must be > 0") instead of CLI11's range to DBL_MAX.
CLI::Validator positive_number();

// A subcommand with the global options.
CLI::App* add_command(Commands& commands, const std::string& name, const std::string& about);

void register_import(Commands& commands);
void register_sessions(Commands& commands);
void register_show(Commands& commands);
void register_fit(Commands& commands);
void register_fits(Commands& commands);
void register_accept(Commands& commands);
void register_batch(Commands& commands);
void register_report(Commands& commands);
void register_export(Commands& commands);
void register_certificate(Commands& commands);
void register_validate(Commands& commands);
void register_design(Commands& commands);
void register_sim(Commands& commands);
void register_probe(Commands& commands);
void register_move(Commands& commands);
void register_table(Commands& commands);  // stop, home, reset
void register_run(Commands& commands);
void register_resume(Commands& commands);
void register_demo(Commands& commands);
void register_serve(Commands& commands);
void register_tag(Commands& commands);
void register_note(Commands& commands);
void register_sensor(Commands& commands);
void register_delete(Commands& commands);
void register_push(Commands& commands);
void register_help(Commands& commands);

}  // namespace rig::cli
