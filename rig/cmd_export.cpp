// rig export ID [--fit N] --format json|csv|c-header [-o FILE]
#include <iostream>
#include <memory>

#include "command.h"
#include "export_formats.h"
#include "output.h"
#include "output_file.h"

namespace rig::cli {

namespace {

struct ExportArgs {
  int64_t session = 0;
  std::optional<int64_t> fit;
  std::string format;
  std::string output;
};

std::string render(const ExportArgs& args, const db::SessionRecord& session,
                   const db::FitRecord& fit) {
  if (args.format == "json") return export_json(session, fit).dump(2) + "\n";
  if (args.format == "csv") return export_csv(session, fit);
  return export_c_header(session, fit);
}

int run_export(const GlobalOptions& global, const ExportArgs& args) {
  const db::Store store = open_store(global, /*write=*/false);
  const db::SessionRecord session = store.session(args.session);
  const db::FitRecord fit = store.fit(args.session, args.fit);
  const std::string text = render(args, session, fit);
  if (args.output.empty() || args.output == "-") {
    std::cout << text;
  } else {
    write_output_file(args.output, text, database_files(global.db_path));
    std::cerr << "wrote " << args.format << " of session " << session.id << " fit " << fit.id
              << " to " << args.output << '\n';
  }
  return 0;
}

}  // namespace

void register_export(Commands& commands) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = commands.app.add_subcommand("export", "Export a fit's correction for a deployed sensor");
  cmd->add_option("id", args->session, "Session id")->required();
  cmd->add_option("--fit", args->fit, "Fit id (default: the session's latest)");
  cmd->add_option("--format", args->format, "json, csv or c-header")
      ->required()
      ->check(CLI::IsMember({"json", "csv", "c-header"}));
  cmd->add_option("-o,--output", args->output, "Output file (default: stdout)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_export(commands.global, *args); };
  });
}

}  // namespace rig::cli
