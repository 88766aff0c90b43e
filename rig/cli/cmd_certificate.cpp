// rig certificate ID [--fit N] [--force] -o FILE.html: the calibration certificate of the
// session's accepted fit (another, or one that failed its quality gates, only with --force).
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/files.h"
#include "rig/app/export/certificate.h"
#include "version.h"

namespace rig::cli {

namespace {

struct CertificateArgs {
  SessionArg session;
  std::string output;
  app::CertificateChoice choice;
};

int run_certificate(const GlobalOptions& global, const CertificateArgs& args) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const int64_t session = args.session.in(store);
  const app::Certificate certificate = app::make_certificate(store, session, kVersion, args.choice);
  const std::string html = app::render_certificate_html(certificate);
  if (certificate.gates_overridden)
    std::cerr << "rig: warning: fit " << certificate.fit_id
              << " failed its quality gates: the certificate is stamped \"quality gates "
                 "overridden\"\n";
  const bool to_stdout = args.output.empty() || args.output == "-";
  if (!to_stdout)
    app::write_file_atomically(args.output, html, app::database_files(global.db_path));
  if (global.json) {
    nlohmann::json out = {
        {"session", certificate.session_id},
        {"fit", certificate.fit_id},
        {"number", certificate.number},
        {"standing", certificate.standing},
        {"gates_overridden", certificate.gates_overridden.has_value()},
        {"uncertainty",
         certificate.uncertainty ? app::uncertainty_json(*certificate.uncertainty) : nullptr}};
    if (!to_stdout)
      out["output"] = args.output;
    else
      out["html"] = html;
    print_json(out);
  } else if (to_stdout) {
    std::cout << html;
  } else {
    std::cerr << "wrote certificate " << certificate.number << " (session "
              << certificate.session_id << ", fit " << certificate.fit_id << ") to " << args.output
              << '\n';
  }
  return 0;
}

}  // namespace

void register_certificate(Commands& commands) {
  auto args = std::make_shared<CertificateArgs>();
  CLI::App* cmd = add_command(commands, "certificate",
                              "A one-page calibration certificate (HTML, prints on A4) of the "
                              "session's accepted fit");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("--fit", args->choice.fit,
                  "Fit id (default: the session's accepted fit; another fit needs --force)");
  cmd->add_flag("--force", args->choice.force,
                "Issue it for a fit that is not the accepted one, or that failed its quality "
                "gates: the heading then says so (\"quality gates overridden\", with the reasons)");
  cmd->add_option("-o,--output", args->output, "Output file (default: stdout)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_certificate(commands.global, *args); };
  });
}

}  // namespace rig::cli
