// rig export ID [--fit N] --format json|csv|c-header [-o FILE]
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/export_formats.h"
#include "rig/app/files.h"
#include "rig/app/fits.h"

namespace rig::cli {

namespace {

struct ExportArgs {
  int64_t session = 0;
  std::optional<int64_t> fit;
  std::string format;
  std::string output;
  bool force = false;
};

int run_export(const GlobalOptions& global, const ExportArgs& args) {
  const std::optional<app::ExportFormat> format = app::export_format_from_string(args.format);
  if (!format) throw std::invalid_argument("--format: expected json, csv or c-header");
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const app::ExportChoice choice =
      app::choose_export_fit(store, args.session, args.fit, args.force);
  if (choice.warning) std::cerr << "rig: warning: " << *choice.warning << '\n';
  const app::Report& report = choice.report;
  const std::string text = app::render_export(report, *format);
  const bool to_stdout = args.output.empty() || args.output == "-";
  if (!to_stdout) app::write_file_atomically(args.output, text, app::database_files(global.db_path));
  if (global.json && to_stdout && *format == app::ExportFormat::kJson) {
    std::cout << text;  // the contract is already one JSON object
  } else if (global.json) {
    // One JSON object on stdout: where the file went, or its text.
    nlohmann::json out = {{"session", report.session.id},
                          {"fit", report.fit.id},
                          {"format", args.format}};
    if (!to_stdout) out["output"] = args.output;
    else out["text"] = text;
    print_json(out);
  } else if (to_stdout) {
    std::cout << text;
  }
  if (!to_stdout)
    std::cerr << "wrote " << args.format << " of session " << report.session.id << " fit "
              << report.fit.id << " to " << args.output << '\n';
  return 0;
}

}  // namespace

void register_export(Commands& commands) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = add_command(commands, "export", "Export a fit's correction for a deployed sensor");
  cmd->add_option("id", args->session, "Session id")->required();
  cmd->add_option("--fit", args->fit,
                  "Fit id (default: the session's accepted fit, else its latest, with a warning)");
  cmd->add_flag("--force", args->force, "Export a fit that the quality gates rejected");
  cmd->add_option("--format", args->format, "json, csv or c-header")
      ->required()
      ->check(CLI::IsMember({"json", "csv", "c-header"}));
  cmd->add_option("-o,--output", args->output, "Output file (default: stdout)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_export(commands.global, *args); };
  });
}

}  // namespace rig::cli
