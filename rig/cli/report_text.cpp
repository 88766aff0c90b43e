#include <algorithm>
#include <cmath>
#include <string>

#include "output.h"
#include "report.h"
#include "report_sections.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/fit/fits.h"
#include "table.h"

namespace rig::cli {

namespace {

using solver::FitResult;
using solver::Mat3;
using solver::Vec3;

void print_parameters(std::ostream& out, const FitResult& r) {
  out << (r.model == solver::Model::kOrthogonality
              ? "Parameters (degrees; standard errors from the sinusoids' residuals)\n"
              : "Parameters (standard errors from the Jacobian at the solution)\n");
  Table table({"name", "value", "std error"});
  for (const auto& p : r.parameters) {
    // b1..b3 (and Fc) are fields in nT; the orthogonality fit's "b" is an angle.
    const bool field =
        r.model != solver::Model::kOrthogonality && !p.name.empty() && p.name[0] == 'b';
    table.add({p.name, fixed(p.value, field ? 2 : 6), fixed(p.std_error, field ? 2 : 6)});
  }
  table.print(out);
  out << '\n';
}

void print_model(std::ostream& out, const FitResult& r, const std::string& c_source) {
  if (r.model == solver::Model::kAttitude) {
    out << "Model Fm = A F + b with F = R^T B_lab: the lab field seen through the attitude\n";
    print_matrix(out, "A", r.A, 5);
    print_vector(out, "b", r.b, 2);
    out << "Correction F^ = M (Fm - b), M = A^-1\n";
  } else if (r.model == solver::Model::kAffine) {
    out << "Model Fm = A F + b (paper eq. 15)\n";
    print_matrix(out, "A", r.A, 5);
    print_vector(out, "b", r.b, 2);
    out << "Correction F^ = M (Fm - b), M = A^-1\n";
  } else {
    out << "Model |M (Fm - b)| = |F|, M upper triangular (attitude-independent)\n";
  }
  print_matrix(out, "M", r.M, 6);
  print_vector(out, "b", r.b, 2);
  if (r.decomposition) {
    const auto& d = *r.decomposition;
    out << "Decomposition A = K C, b = (K + I) Fc"
        << (d.orthogonality_given
                ? " (C from " + (c_source.empty() ? std::string("the options") : c_source) + ")"
                : std::string(" (C = I: sensor axes taken as orthogonal)"))
        << '\n';
    if (d.orthogonality_given) print_matrix(out, "C", d.C, 6);
    print_matrix(out, "K", d.K, 5);
    print_vector(out, "Fc", d.Fc, 2);
  }
  out << "Condition number " << fixed(r.condition_number, 1);
  if (r.sphere_coverage) out << ", sphere coverage " << fixed(100 * *r.sphere_coverage, 0) << "%";
  out << "\n\n";
}

std::vector<std::string> reading_row(const solver::ReadingResult& x, bool any_vector) {
  std::vector<std::string> row{x.label, std::string(solver::to_string(x.set)),
                               fixed(x.before_nT, 1), fixed(x.after_nT, 1),
                               x.cv_after_nT ? fixed(*x.cv_after_nT, 1) : "-"};
  if (any_vector)
    row.push_back(x.vector_residual_nT ? fixed(x.vector_residual_nT->norm(), 1) : "-");
  row.push_back(x.outlier ? "yes" : "");
  return row;
}

// Streamed: the rows of 10^6 readings are never all in memory, as text or as results: the
// readings are visited a block at a time (from the store when the report left them there,
// issue 25), once to the first with a vector residual (whether the table has its column: the
// first block but for scalar references) and once for the rows and the count.
void print_readings(std::ostream& out, const app::Report& report, const db::Store* store,
                    const ReadingRows& rows) {
  out << "Total-field error per reading, nT (before |Fm|-|F|, after |F^|-|F|)\n";
  bool any_vector = false;
  app::visit_report_readings(report, store, {}, [&](std::size_t, auto readings, auto) {
    any_vector = std::any_of(readings.begin(), readings.end(),
                             [](const auto& x) { return x.vector_residual_nT.has_value(); });
    return !any_vector;
  });
  std::vector<std::string> header{"label", "set", "before", "after", "cv after"};
  if (any_vector) header.push_back("|F^-F|");
  header.push_back("outlier");
  StreamingTable table(header, out);
  int64_t total = 0;
  app::visit_report_readings(report, store, {}, [&](std::size_t at, auto readings, auto) {
    for (std::size_t k = 0; k < readings.size(); ++k) {
      const auto i = static_cast<int64_t>(at + k);
      if (i >= rows.offset && (!rows.limit || i - rows.offset < *rows.limit))
        table.add(reading_row(readings[k], any_vector));
    }
    total = static_cast<int64_t>(at + readings.size());
    return true;
  });
  table.finish();
  const int64_t first = std::min(rows.offset, total);
  const int64_t last = rows.limit ? std::min(total, first + *rows.limit) : total;
  if (last - first < total) {
    out << "readings " << first + 1 << " to " << last << " of " << total
        << " shown (--offset, --limit, --all-readings); the summary below is of all\n";
  }
  out << '\n';
}

void add_summary_rows(Table& table, const std::string& name, const solver::SetSummary& s) {
  auto row = [&](const std::string& when, const solver::ErrorStats& e) {
    table.add({name, when, std::to_string(e.n), fixed(e.min, 1), fixed(e.max, 1), fixed(e.mean, 1),
               fixed(e.rms, 1), fixed(e.max_abs, 1)});
  };
  row("before", s.before);
  row("after", s.after);
}

void print_summaries(std::ostream& out, const FitResult& r) {
  out << "Summary, nT\n";
  Table table({"set", "", "n", "min", "max", "mean", "rms", "max |e|"});
  add_summary_rows(table, "fit", r.fit_set);
  if (r.test_set) add_summary_rows(table, "test", *r.test_set);
  if (r.cross_validation) add_summary_rows(table, r.cross_validation_method, *r.cross_validation);
  table.print(out);
  out << '\n';
}

void print_diagnostics(std::ostream& out, const FitResult& r) {
  out << "Outliers: ";
  if (r.outliers.empty()) out << "none";
  for (size_t i = 0; i < r.outliers.size(); ++i)
    out << (i ? ", " : "") << app::terminal_text(r.outliers[i]);
  out << '\n';
  for (const auto& w : r.warnings) out << "Warning: " << app::terminal_text(w) << '\n';
  const auto& s = r.summary;
  out << "Solver: " << s.algorithm << ", ";
  if (r.model != solver::Model::kOrthogonality)  // closed form: no iterations, no cost
    out << s.end_state << " (NLopt " << s.termination << "), " << s.iterations
        << " evaluations, cost " << s.initial_cost << " -> " << s.final_cost << ", ";
  out << fixed(1e3 * s.seconds, 1) << " ms\n";
}

}  // namespace

namespace {

// The verdict comes first: whether this fit may go out, and why not.
void print_verdict(std::ostream& out, const app::Report& report) {
  const db::FitRecord& fit = report.fit;
  switch (app::fit_standing(fit)) {
    case app::FitStanding::kAccepted:
      out << "Verdict: ACCEPTED by " << app::terminal_text(fit.accepted_by.value_or("?")) << " at "
          << app::terminal_text(fit.accepted_at.value_or("?")) << "\n";
      break;
    case app::FitStanding::kGatesOverridden:
      out << "Verdict: ACCEPTED WITH ITS QUALITY GATES OVERRIDDEN by "
          << app::terminal_text(fit.accepted_by.value_or("?")) << " at "
          << app::terminal_text(fit.accepted_at.value_or("?")) << "; it failed:\n";
      for (const auto& reason : fit.reasons) out << "  - " << app::terminal_text(reason) << '\n';
      break;
    case app::FitStanding::kRejected:
      out << "Verdict: REJECTED, export refuses it\n";
      for (const auto& reason : fit.reasons) out << "  - " << app::terminal_text(reason) << '\n';
      break;
    case app::FitStanding::kCandidate:
      out << "Verdict: candidate (passed the quality gates; not accepted yet)\n";
      break;
  }
  for (const auto& w : app::verdict_warnings(fit.result)) out << "  Warning: " << w << '\n';
  if (fit.id != 0) out << "Standing: " << app::terminal_text(app::standing_text(fit)) << '\n';
  if (report.newer_candidate)
    out << "Newer candidate: " << app::fit_brief_text(*report.newer_candidate)
        << " (this report shows the session's accepted fit; rig report " << report.session.id
        << " --fit " << report.newer_candidate->id << ")\n";
}

}  // namespace

void print_report_text(std::ostream& out, const app::Report& report, const ReadingRows& rows,
                       const db::Store* store) {
  const db::SessionRecord& session = report.session;
  const db::FitRecord& fit = report.fit;
  const FitResult& r = fit.result;
  print_verdict(out, report);
  out << "Session " << session.id << " (" << app::terminal_text(session.source);
  if (session.sensor) out << ", sensor " << app::terminal_text(*session.sensor);
  out << "), "
      << (fit.id ? "fit " + std::to_string(fit.id) : std::string("fit not stored (--dry-run)"))
      << ", " << app::terminal_text(fit.created) << "\n";
  out << "Model " << solver::to_string(r.model) << ", loss " << solver::to_string(r.loss);
  if (r.loss != solver::Loss::kL2)
    out << " (scale " << fixed(r.loss_scale_nT, 1) << " nT"
        << (fit.options.auto_loss_scale() ? ", estimated from the data" : "") << ")";
  out << "\n\n";
  if (r.model == solver::Model::kOrthogonality) {
    print_orthogonality(out, r);
    print_parameters(out, r);
    print_diagnostics(out, r);
    return;
  }
  print_lab_field(out, r);
  print_model(out, r, fit.options.orthogonality_source);
  print_thermal(out, r);
  print_parameters(out, r);
  print_uncertainty(out, report.uncertainty);
  print_readings(out, report, store, rows);
  print_summaries(out, r);
  print_drift(out, r);
  print_composition(out, r);
  print_diagnostics(out, r);
}

}  // namespace rig::cli
