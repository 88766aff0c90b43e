// rig push [ID...] [--to postgresql://...]: finished sessions into the central store.
#include <cstdlib>
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/central/push.h"
#include "rig/app/common/text_escape.h"

namespace rig::cli {

namespace {

struct PushArgs {
  std::vector<int64_t> sessions;
  std::string to;
};

int run_push(const GlobalOptions& global, const PushArgs& args) {
  app::PushRequest request;
  request.database = global.db_path;
  request.central = args.to;
  if (request.central.empty())
    if (const char* env = std::getenv("RIG_CENTRAL")) request.central = env;
  request.sessions = args.sessions;
  const app::PushReport report = app::push_sessions(request);
  if (global.json) {
    print_json(app::push_report_json(report));
    return 0;
  }
  for (const auto& r : report.pushed) {
    std::cout << "session " << r.local_id << " (" << r.uuid << "): " << db::to_string(r.outcome)
              << ", central id " << r.central_id;
    if (r.outcome != db::PushOutcome::kUnchanged) std::cout << ", " << r.rows << " rows";
    std::cout << '\n';
    for (const auto& note : r.notes) std::cout << "  note: " << app::terminal_text(note) << '\n';
  }
  for (const auto& s : report.skipped)
    std::cout << "session " << s.id << ": not pushed, " << s.reason << " (push it when it ends)\n";
  if (report.pushed.empty() && report.skipped.empty()) std::cout << "no sessions to push\n";
  std::cerr << "pushed to " << report.central << '\n';
  return 0;
}

}  // namespace

void register_push(Commands& commands) {
  auto args = std::make_shared<PushArgs>();
  CLI::App* cmd =
      add_command(commands, "push", "Copy finished sessions to the lab's central PostgreSQL store");
  cmd->add_option("ids", args->sessions, "Session ids (default: every finished session)");
  cmd->add_option("--to", args->to, "The central store, postgresql://... (default $RIG_CENTRAL)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_push(commands.global, *args); };
  });
}

}  // namespace rig::cli
