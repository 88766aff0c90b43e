// rig fits ID: a session's fits with their standing;
// rig accept ID --fit N [--by NAME] [--force --reason TEXT]; rig accept --batch ID [--by NAME]
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "batch_commands.h"
#include "command.h"
#include "output.h"
#include "rig/app/common/store_access.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/fit/fits.h"
#include "table.h"

namespace rig::cli {

namespace {

std::string rms_text(const nlohmann::json& value) {
  return value.is_null() ? "-" : fixed(value.get<double>(), 1);
}

int run_fits(const GlobalOptions& global, const SessionArg& named) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const int64_t session = named.in(store);
  const nlohmann::json fits = app::fits_json(store.fits(session));
  if (global.json) {
    print_json({{"session", session}, {"fits", fits}});
    return 0;
  }
  if (fits.empty()) {
    std::cerr << "session " << session << " has no fits yet (rig fit " << session << ")\n";
    return 0;
  }
  Table table({"fit", "model", "loss", "created", "n fit", "n test", "after fit", "after test",
               "after cv", "condition", "status"});
  for (const auto& f : fits) {
    std::string status = f["standing"].get<std::string>();
    if (!f["accepted_by"].is_null()) status += " by " + f["accepted_by"].get<std::string>();
    table.add({std::to_string(f["id"].get<int64_t>()), f["model"], f["loss"], f["created"],
               std::to_string(f["n_fit"].get<int>()), std::to_string(f["n_test"].get<int>()),
               rms_text(f["after_rms_fit_nT"]), rms_text(f["after_rms_test_nT"]),
               rms_text(f["after_rms_cv_nT"]), fixed(f["condition_number"].get<double>(), 1),
               status});
  }
  std::cout << "Fits of session " << session << " (after RMS in nT)\n";
  table.print(std::cout);
  for (const auto& f : fits) {
    for (const auto& reason : f["reasons"])
      std::cout << "fit " << f["id"].get<int64_t>()
                << " failed a quality gate: " << app::terminal_text(reason.get<std::string>())
                << '\n';
  }
  return 0;
}

struct AcceptArgs {
  SessionArg session;
  std::optional<int64_t> fit;
  std::string by;
  bool force = false;
  std::string reason;
  std::optional<int64_t> batch;
};

// Accepting is a reviewer's decision about one fit, so accept never picks one by itself, not
// even the only one: without --fit it names the session's fits, the next command one paste away.
[[noreturn]] void fit_required(const db::Store& store, int64_t session) {
  const std::vector<db::FitRecord> fits = store.fits(session, db::FitReadings::kWithout);
  const std::string id = std::to_string(session);
  if (fits.empty())
    throw std::invalid_argument("--fit is required, and session " + id +
                                " has no fits yet (rig fit " + id + ")");
  const std::string again = "rig accept " + id + " --fit ";
  if (fits.size() == 1) {
    const std::string fit = std::to_string(fits.front().id);
    throw std::invalid_argument("--fit is required: the session has one fit, " + fit + ": " +
                                again + fit);
  }
  std::string list;
  for (const auto& f : fits)
    list += (list.empty() ? "" : ", ") + std::to_string(f.id) + " (" +
            std::string(solver::to_string(f.result.model)) + ", " +
            std::string(app::to_string(app::fit_standing(f))) + ")";
  throw std::invalid_argument("--fit is required: session " + id + " has " +
                              app::counted(static_cast<long long>(fits.size()), "fit") + ", " +
                              list + ": " + again + "N (rig fits " + id + " compares them)");
}

int run_accept(const GlobalOptions& global, const AcceptArgs& args) {
  if (args.batch)
    return run_accept_batch(global, *args.batch, args.by.empty() ? app::current_user() : args.by);
  if (args.session.text.empty())
    throw std::invalid_argument("give a session ID (with --fit N), or --batch ID");
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  if (!args.fit) fit_required(store, session);
  const db::FitRecord fit =
      app::accept_fit(store, session, *args.fit, args.by.empty() ? app::current_user() : args.by,
                      args.force, args.reason);
  if (global.json) {
    print_json({{"session", session},
                {"fit", fit.id},
                {"status", db::to_string(fit.status)},
                {"accepted_by", fit.accepted_by.value_or("")},
                {"accepted_at", fit.accepted_at.value_or("")}});
  } else {
    std::cerr << "session " << session << ": fit " << fit.id << " accepted by "
              << app::terminal_text(fit.accepted_by.value_or(""))
              << "; rig export takes it from now on\n";
    if (app::fit_standing(fit) == app::FitStanding::kGatesOverridden)
      std::cerr << "rig: warning: " << app::terminal_text(app::standing_text(fit))
                << "; rig certificate and the firmware exports release it only with --force, "
                   "marked so\n";
  }
  return 0;
}

}  // namespace

void register_fits(Commands& commands) {
  auto session = std::make_shared<SessionArg>();
  CLI::App* cmd = add_command(commands, "fits", "List a session's fits and which is accepted");
  cmd->add_option("id", session->text, kSessionHelp)->required();
  cmd->callback([&commands, session] {
    commands.selected = [&commands, session] { return run_fits(commands.global, *session); };
  });
}

void register_accept(Commands& commands) {
  auto args = std::make_shared<AcceptArgs>();
  CLI::App* cmd =
      add_command(commands, "accept", "Accept a fit of a session: the one rig export takes");
  CLI::Option* id = cmd->add_option("id", args->session.text, kSessionHelp);
  CLI::Option* fit =
      cmd->add_option("--fit", args->fit, "Fit id (required; rig fits ID lists them)");
  cmd->add_option("--batch", args->batch,
                  "Accept every sensor's candidate fit that passed its gates in this batch, and "
                  "list the rest")
      ->excludes(id)
      ->excludes(fit);
  cmd->add_option("--by", args->by, "Who accepts (default: the login name)");
  cmd->add_flag("--force", args->force,
                "Accept a fit that the quality gates rejected (with --reason)");
  cmd->add_option("--reason", args->reason,
                  "With --force: why the rejected fit is accepted anyway (kept in the session's "
                  "events with who accepted it and the gates' reasons)");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_accept(commands.global, *args); };
  });
}

}  // namespace rig::cli
