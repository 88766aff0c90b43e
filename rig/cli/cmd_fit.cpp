// rig fit ID [--model] [--loss] [--loss-scale NT] [--orthogonality FILE | --orthogonality-from S]
//            [--lab-field X,Y,Z | --lab-field-from S] [--phase P] [--chain L,L,L] [--compose M]
//            [--thermal linear|quadratic] [--test-session S]
// rig report ID [--fit N]
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "report.h"
#include "rig/app/common/files.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/review/report_html.h"
#include "version.h"

namespace rig::cli {

namespace {

// The per-reading table's default length: every reading of a lab session (the paper's have
// 9 to 30), not a million lines of an imported archive. The footer says how to see the rest.
constexpr int64_t kDefaultReadingRows = 1000;

struct ReadingRowArgs {
  ReadingRows rows;
  std::optional<int64_t> limit;  // default: kDefaultReadingRows (text), 50 (html)
  bool all = false;
};

struct FitArgs : app::FitChoices {
  SessionArg session;
  bool dry_run = false;
  ReadingRowArgs rows;
};

// --offset, --limit and --all-readings of the per-reading table of the text report.
void add_reading_rows(CLI::App* cmd, ReadingRowArgs* rows) {
  cmd->add_option("--offset", rows->rows.offset, "Per-reading rows to skip (text and HTML report)")
      ->check(CLI::NonNegativeNumber);
  auto* limit = cmd->add_option("--limit", rows->limit,
                                "Per-reading rows to print at most (default " +
                                    std::to_string(kDefaultReadingRows) +
                                    " in the text report, 50 in the HTML one)")
                    ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--all-readings", rows->all, "Print every reading's row (text and HTML report)")
      ->excludes(limit);
}

ReadingRows rows_of(const ReadingRowArgs& args) {
  ReadingRows rows = args.rows;
  if (!args.all) rows.limit = args.limit.value_or(kDefaultReadingRows);
  return rows;
}

// The HTML report lists the worst readings and one page of them (its figures and summaries
// are of every reading): --offset and --limit choose the page, as for the text report.
app::ReadingPage html_page_of(const ReadingRowArgs& args) {
  app::ReadingPage page;
  page.offset = args.rows.offset;
  if (args.all) page.limit = INT64_MAX;
  if (args.limit) page.limit = *args.limit;
  return page;
}

int run_fit(const GlobalOptions& global, const FitArgs& args) {
  // A dry run stores nothing, so it reads as the reading commands do (an archive too).
  db::Store store =
      open_store(global, args.dry_run ? app::StoreAccess::kRead : app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  const app::FitRequest request = app::fit_request(args, store.session(session));
  const app::Report report = args.dry_run ? app::fit_preview(store, session, request)
                                          : app::fit_and_store(store, session, request);
  if (!args.dry_run && report.fit.status == db::FitStatus::kRejected)
    std::cerr << "rig: fit " << report.fit.id << " stored REJECTED: export refuses it\n";
  for (const auto& w : app::verdict_warnings(report.fit.result))
    std::cerr << "rig: warning: " << w << '\n';
  if (const auto w = app::uncorrected_drift_warning(report.fit.result))
    std::cerr << "rig: warning: " << *w << '\n';
  if (global.json)
    app::write_report_json(report, std::cout);
  else
    print_report_text(std::cout, report, rows_of(args.rows));
  return 0;
}

struct ReportArgs {
  SessionArg session;
  std::optional<int64_t> fit;
  std::string format = "text";
  std::string output;
  ReadingRowArgs rows;
};

int run_report(const GlobalOptions& global, const ReportArgs& args) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const int64_t session = args.session.in(store);
  // Every format reads the fit's readings from the store a block at a time.
  const app::Report report = app::load_report(store, session, args.fit, db::FitReadings::kWithout);
  if (args.format == "html") {
    const std::string page =
        app::render_report_html(report, store, std::nullopt, kVersion, html_page_of(args.rows));
    if (args.output.empty() || args.output == "-") {
      std::cout << page;
    } else {
      app::write_file_atomically(args.output, page, app::database_files(global.db_path));
      if (global.json)
        print_json({{"session", report.session.id},
                    {"fit", report.fit.id},
                    {"format", "html"},
                    {"output", args.output}});
      else
        std::cerr << "wrote the report of session " << report.session.id << " fit " << report.fit.id
                  << " to " << args.output << '\n';
    }
    return 0;
  }
  if (!args.output.empty()) throw std::invalid_argument("-o is for --format html");
  if (global.json || args.format == "json")
    app::write_report_json(report, store, std::cout);
  else
    print_report_text(std::cout, report, rows_of(args.rows), &store);
  return 0;
}

}  // namespace

void register_fit(Commands& commands) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* cmd = add_command(commands, "fit", "Fit a compensation model to a session");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("--model", args->model,
                  "affine (paper eq. 15), scalar (total field only), attitude (one phase against "
                  "the lab field) or orthogonality (plane scans, eqs. 1-4); default: the "
                  "procedure's, else affine")
      ->check(CLI::IsMember({"affine", "scalar", "attitude", "orthogonality"}));
  cmd->add_option("--loss", args->loss, "l2, huber or cauchy (default l2)")
      ->check(CLI::IsMember({"l2", "huber", "cauchy"}));
  cmd->add_option("--loss-scale", args->loss_scale_nT,
                  "Scale of the robust loss, nT (default: estimated from the data, from the MAD "
                  "of the residuals, at every reweighting)")
      ->check(positive_number());
  cmd->add_option("--outlier-threshold", args->outlier_threshold,
                  "Flag readings beyond this many robust scales (default 4)")
      ->check(positive_number());
  auto* c_file = cmd->add_option("--orthogonality", args->orthogonality_file,
                                 "TOML file with the sensor's non-orthogonality matrix C (eq. 4)")
                     ->check(CLI::ExistingFile);
  cmd->add_option("--orthogonality-from", args->orthogonality_from,
                  "Use C from this session's latest orthogonality fit")
      ->excludes(c_file);
  auto* field = cmd->add_option("--lab-field", args->lab_field,
                                "Lab field X,Y,Z in nT, table frame (attitude model; default: "
                                "the session's rig profile's [site]; an import has none)");
  cmd->add_option("--lab-field-from", args->lab_field_from,
                  "Estimate the lab field from this session's reference (or only) phase")
      ->excludes(field);
  cmd->add_option("--drift", args->drift,
                  "The lab field's drift: reference (take out what the reference magnetometer "
                  "logged through the run; the default when it logged), revisits (estimate it "
                  "from the procedure's revisits of one attitude, [drift] revisit_every; the "
                  "default when they ran and no reference logged) or none (fit as if the field "
                  "stood still)")
      ->check(CLI::IsMember({"reference", "revisits", "none"}));
  cmd->add_option(
         "--thermal", args->thermal,
         "Fit across temperature (issue 31): the offsets (linear or quadratic) and the "
         "scale (linear) as polynomials in T - T0 over every temperature point, "
         "cross-validated leaving one point out (affine, attitude and scalar models; scalar "
         "against the lab field's total)")
      ->check(CLI::IsMember({"linear", "quadratic"}));
  cmd->add_option("--test-session", args->test_session,
                  "Also evaluate the fit on this session's readings (at their temperatures): "
                  "they become the test set");
  cmd->add_flag("--include-unstable", args->include_unstable,
                "Also fit steps stored unstable (left out by default)");
  cmd->add_option("--phase", args->phase,
                  "Phase to fit: attitude model (default: carrier, else the only one), "
                  "orthogonality (default: the only phase with scans, else reference)");
  cmd->add_option("--chain", args->chain,
                  "Kinematic chain outer,middle,inner, e.g. +z,+x,+y (default: the session's rig "
                  "profile's; an import has none)");
  cmd->add_option("--compose", args->compose,
                  "Also calibrate the sensor itself on the reference phase (attitude or scalar) "
                  "and compose it with the carrier compensation")
      ->check(CLI::IsMember({"attitude", "scalar"}));
  cmd->add_flag("--no-cross-validation", args->no_cross_validation,
                "Skip leave-one-out / k-fold cross-validation");
  cmd->add_flag("--dry-run", args->dry_run, "Fit and print the report; store nothing");
  add_reading_rows(cmd, &args->rows);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_fit(commands.global, *args); };
  });
}

void register_report(Commands& commands) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = add_command(commands, "report", "Print a stored fit again");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("--fit", args->fit,
                  "Fit id (default: the session's accepted fit, else its latest)");
  cmd->add_option("--format", args->format,
                  "text, json, or html (one self-contained page: inline CSS and SVG, prints on A4)")
      ->check(CLI::IsMember({"text", "json", "html"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Output file for --format html (default: stdout)");
  add_reading_rows(cmd, &args->rows);
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_report(commands.global, *args); };
  });
}

}  // namespace rig::cli
