// The text report's section on the lab field's drift (issue 28): which correction the fit
// applied and, when one was, the summary with and without it (app::drift_report).
#include <cctype>

#include "output.h"
#include "report_sections.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/review/drift_report.h"
#include "table.h"

namespace rig::cli {

void print_drift(std::ostream& out, const solver::FitResult& r) {
  const auto d = app::drift_report(r);
  if (!d) return;
  std::string statement = d->statement;
  // "Drift correction: ..." opens a section here.
  statement.front() =
      static_cast<char>(std::toupper(static_cast<unsigned char>(statement.front())));
  out << app::terminal_text(statement) << '\n';
  if (!d->rows.empty()) {
    Table table({"set", "", "before rms", "after rms", "after max |e|"});
    for (const auto& row : d->rows)
      table.add({row.set, row.when, fixed(row.summary.before.rms, 2),
                 fixed(row.summary.after.rms, 2), fixed(row.summary.after.max_abs, 2)});
    table.print(out);
  }
  out << '\n';
}

}  // namespace rig::cli
