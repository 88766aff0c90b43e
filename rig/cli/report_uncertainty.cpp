// The text report's "Predicted beside achieved" section (issue 27), from the report model.
#include <iterator>

#include "report_sections.h"
#include "rig/app/review/uncertainty.h"
#include "table.h"

namespace rig::cli {

void print_uncertainty(std::ostream& out, const std::optional<app::UncertaintyCheck>& check) {
  if (!check) return;
  out << "Predicted beside achieved standard errors\n";
  if (!check->missing.empty()) {
    out << "  no prediction: " << check->missing << "\n\n";
    return;
  }
  if (check->unexplained) out << "  WARNING: " << app::unexplained_error_text(*check) << '\n';
  out << "  prediction from " << check->basis << '\n';
  Table table({std::begin(app::kUncertaintyHeaders), std::end(app::kUncertaintyHeaders)});
  for (auto& row : app::uncertainty_rows(*check)) table.add(std::move(row));
  table.print(out);
  if (const std::string test = app::test_after_rms_text(*check); !test.empty()) out << test << '\n';
  out << '\n';
}

}  // namespace rig::cli
