// rig fit ID [--model] [--loss] [--loss-scale NT] [--orthogonality FILE]; rig report ID
#include <iostream>
#include <memory>

#include "command.h"
#include "orthogonality_file.h"
#include "output.h"
#include "report.h"
#include "rig/solver/fit.h"

namespace rig::cli {

namespace {

struct FitArgs {
  int64_t session = 0;
  std::string model = "affine";
  std::string loss = "l2";
  double loss_scale_nT = 100.0;
  double outlier_threshold = 4.0;
  std::string orthogonality_file;
  bool no_cross_validation = false;
};

int run_fit(const GlobalOptions& global, const FitArgs& args) {
  solver::FitOptions options;
  // CLI11 has already checked the names against the same lists.
  options.model = *solver::model_from_string(args.model);
  options.loss = *solver::loss_from_string(args.loss);
  options.loss_scale_nT = args.loss_scale_nT;
  options.outlier_threshold = args.outlier_threshold;
  options.cross_validate = !args.no_cross_validation;
  if (!args.orthogonality_file.empty())
    options.orthogonality = read_orthogonality_file(args.orthogonality_file);
  if (std::string error; !options.is_valid(&error)) throw std::invalid_argument(error);

  db::Store store = open_store(global, /*write=*/true);
  const db::SessionRecord session = store.session(args.session);
  const auto pairs = store.reading_pairs(args.session);
  if (pairs.empty())
    throw std::invalid_argument("session " + std::to_string(args.session) +
                                " has no paired readings to fit");
  const solver::FitResult result = solver::fit(pairs, options);
  const int64_t fit_id = store.add_fit(args.session, options, result);
  const db::FitRecord record = store.fit(args.session, fit_id);
  const db::SessionRecord updated = store.session(args.session);
  if (global.json) print_json(report_json(updated, record));
  else print_report_text(std::cout, updated, record);
  return 0;
}

struct ReportArgs {
  int64_t session = 0;
  std::optional<int64_t> fit;
  std::string format = "text";
};

int run_report(const GlobalOptions& global, const ReportArgs& args) {
  const db::Store store = open_store(global, /*write=*/false);
  const db::SessionRecord session = store.session(args.session);
  const db::FitRecord record = store.fit(args.session, args.fit);
  if (global.json || args.format == "json") print_json(report_json(session, record));
  else print_report_text(std::cout, session, record);
  return 0;
}

}  // namespace

void register_fit(Commands& commands) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* cmd = commands.app.add_subcommand("fit", "Fit a compensation model to a session");
  cmd->add_option("id", args->session, "Session id")->required();
  cmd->add_option("--model", args->model, "affine (paper eq. 15) or scalar (total field only)")
      ->check(CLI::IsMember({"affine", "scalar"}))
      ->capture_default_str();
  cmd->add_option("--loss", args->loss, "l2, huber or cauchy")
      ->check(CLI::IsMember({"l2", "huber", "cauchy"}))
      ->capture_default_str();
  cmd->add_option("--loss-scale", args->loss_scale_nT, "Scale of the robust loss, nT")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--outlier-threshold", args->outlier_threshold,
                  "Flag readings beyond this many robust scales")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--orthogonality", args->orthogonality_file,
                  "TOML file with the sensor's non-orthogonality matrix C (paper eq. 4)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-cross-validation", args->no_cross_validation,
                "Skip leave-one-out / k-fold cross-validation");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_fit(commands.global, *args); };
  });
}

void register_report(Commands& commands) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = commands.app.add_subcommand("report", "Print a stored fit again");
  cmd->add_option("id", args->session, "Session id")->required();
  cmd->add_option("--fit", args->fit, "Fit id (default: the session's latest)");
  cmd->add_option("--format", args->format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_report(commands.global, *args); };
  });
}

}  // namespace rig::cli
