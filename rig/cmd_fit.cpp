// rig fit ID [--model] [--loss] [--loss-scale NT] [--orthogonality FILE | --orthogonality-from S]
//            [--lab-field X,Y,Z | --lab-field-from S] [--phase P] [--chain L,L,L] [--compose M]
// rig report ID [--fit N]
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "orthogonality_file.h"
#include "output.h"
#include "report.h"
#include "rig/procedures/procedure.h"
#include "rig/solver/fit.h"
#include "rig_options.h"
#include "session_fit.h"

namespace rig::cli {

namespace {

// Unset options fall back to the procedure the session ran (its [fit]), then to the defaults.
struct FitArgs {
  int64_t session = 0;
  std::optional<std::string> model;
  std::optional<std::string> loss;
  std::optional<double> loss_scale_nT;
  std::optional<double> outlier_threshold;
  std::string orthogonality_file;
  std::optional<int64_t> orthogonality_from;
  std::string lab_field;
  std::optional<int64_t> lab_field_from;
  std::optional<std::string> phase;
  std::string chain;
  std::optional<std::string> compose;
  bool no_cross_validation = false;
  bool include_unstable = false;
};

FitRequest procedure_defaults(const db::SessionRecord& session) {
  if (!session.procedure) return {};
  const std::string source = "session " + std::to_string(session.id) + " procedure";
  return procedure_request(procedures::parse_procedure(*session.procedure, source));
}

solver::Vec3 parse_lab_field(const std::string& text) {
  solver::Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !in.eof() ||
      !v.allFinite())
    throw std::invalid_argument("--lab-field: expected X,Y,Z in nT (table frame), not '" + text +
                                "'");
  return v;
}

FitRequest request_from(const FitArgs& args, const db::SessionRecord& session) {
  FitRequest request = procedure_defaults(session);
  solver::FitOptions& options = request.options;
  // CLI11 has already checked the names against the same lists.
  if (args.model) options.model = *solver::model_from_string(*args.model);
  if (args.loss) options.loss = *solver::loss_from_string(*args.loss);
  if (args.loss_scale_nT) options.loss_scale_nT = *args.loss_scale_nT;
  if (args.outlier_threshold) options.outlier_threshold = *args.outlier_threshold;
  if (args.no_cross_validation) options.cross_validate = false;
  if (!args.orthogonality_file.empty()) {
    options.orthogonality = read_orthogonality_file(args.orthogonality_file);
    options.orthogonality_source = args.orthogonality_file;
  }
  if (args.orthogonality_from) {
    request.orthogonality_from = args.orthogonality_from;
    options.orthogonality.reset();
  }
  if (!args.orthogonality_file.empty()) request.orthogonality_from.reset();
  if (!args.lab_field.empty()) {
    request.lab_field = {parse_lab_field(args.lab_field), std::nullopt};
  } else if (args.lab_field_from) {
    request.lab_field = {std::nullopt, args.lab_field_from};
  }
  request.phase = args.phase;
  request.include_unstable = args.include_unstable;
  if (!args.chain.empty()) {
    request.chain = parse_chain(args.chain);
    if (!request.chain)
      throw std::invalid_argument("--chain: expected three links outer,middle,inner such as "
                                  "+z,+x,+y, not '" + args.chain + "'");
  }
  if (args.compose) request.compose = solver::model_from_string(*args.compose);
  // The procedure's compose belongs to its paired fit; another model asked for here drops it.
  else if (args.model && options.model != solver::Model::kAffine) request.compose.reset();
  return request;
}

// An option the chosen model would ignore is a mistake worth saying, not a silent no-op.
void refuse_unused_options(const FitArgs& args, const FitRequest& request) {
  const solver::Model model = request.options.model;
  const bool attitude = model == solver::Model::kAttitude;
  const bool uses_field = attitude || request.compose;
  auto refuse = [](const std::string& option, const std::string& when) {
    throw std::invalid_argument(option + " is used only " + when);
  };
  if ((!args.lab_field.empty() || args.lab_field_from) && !uses_field)
    refuse(args.lab_field.empty() ? "--lab-field-from" : "--lab-field",
           "by --model attitude and --compose");
  if (!args.chain.empty() && !uses_field) refuse("--chain", "by --model attitude and --compose");
  if (args.phase && !attitude && model != solver::Model::kOrthogonality)
    refuse("--phase", "by --model attitude and --model orthogonality");
  if ((args.orthogonality_from || !args.orthogonality_file.empty()) &&
      model != solver::Model::kAffine && !attitude)
    refuse(args.orthogonality_from ? "--orthogonality-from" : "--orthogonality",
           "by --model affine and --model attitude (the decomposition K = A C^-1)");
}

int run_fit(const GlobalOptions& global, const FitArgs& args) {
  db::Store store = open_store(global, /*write=*/true);
  const db::SessionRecord session = store.session(args.session);
  const FitRequest request = request_from(args, session);
  refuse_unused_options(args, request);
  const SessionFit made = fit_session(store, args.session, request, load_rig_profile(global));
  const int64_t fit_id = store.add_fit(args.session, made.options, made.result);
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
  cmd->add_option("--model", args->model,
                  "affine (paper eq. 15), scalar (total field only), attitude (one phase against "
                  "the lab field) or orthogonality (plane scans, eqs. 1-4); default: the "
                  "procedure's, else affine")
      ->check(CLI::IsMember({"affine", "scalar", "attitude", "orthogonality"}));
  cmd->add_option("--loss", args->loss, "l2, huber or cauchy (default l2)")
      ->check(CLI::IsMember({"l2", "huber", "cauchy"}));
  cmd->add_option("--loss-scale", args->loss_scale_nT, "Scale of the robust loss, nT (default 100)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--outlier-threshold", args->outlier_threshold,
                  "Flag readings beyond this many robust scales (default 4)")
      ->check(CLI::PositiveNumber);
  auto* c_file = cmd->add_option("--orthogonality", args->orthogonality_file,
                                 "TOML file with the sensor's non-orthogonality matrix C (eq. 4)")
                     ->check(CLI::ExistingFile);
  cmd->add_option("--orthogonality-from", args->orthogonality_from,
                  "Use C from this session's latest orthogonality fit")
      ->excludes(c_file);
  auto* field = cmd->add_option("--lab-field", args->lab_field,
                                "Lab field X,Y,Z in nT, table frame (attitude model; default: "
                                "the rig profile's [site])");
  cmd->add_option("--lab-field-from", args->lab_field_from,
                  "Estimate the lab field from this session's reference (or only) phase")
      ->excludes(field);
  cmd->add_flag("--include-unstable", args->include_unstable,
                "Also fit steps stored unstable (left out by default)");
  cmd->add_option("--phase", args->phase,
                  "Phase to fit: attitude model (default: carrier, else the only one), "
                  "orthogonality (default: the only phase with scans, else reference)");
  cmd->add_option("--chain", args->chain,
                  "Kinematic chain outer,middle,inner, e.g. +z,+x,+y (default: the profile's)");
  cmd->add_option("--compose", args->compose,
                  "Also calibrate the sensor itself on the reference phase (attitude or scalar) "
                  "and compose it with the carrier compensation")
      ->check(CLI::IsMember({"attitude", "scalar"}));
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
