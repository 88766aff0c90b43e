// rig export ID [--fit N] --format json|csv|c-header [-o FILE]
#include <fstream>
#include <iostream>
#include <memory>

#include "command.h"
#include "rig/app/export_formats.h"
#include "output.h"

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

// Writes beside the target and renames, so a reader never sees half a coefficient file.
void write_file(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + partial);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("failed writing " + partial);
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) throw std::runtime_error("cannot rename " + partial + " to " + path + ": " + error.message());
}

int run_export(const GlobalOptions& global, const ExportArgs& args) {
  const db::Store store = open_store(global, /*write=*/false);
  const db::SessionRecord session = store.session(args.session);
  const db::FitRecord fit = store.fit(args.session, args.fit);
  const std::string text = render(args, session, fit);
  if (args.output.empty() || args.output == "-") {
    std::cout << text;
  } else {
    write_file(args.output, text);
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
