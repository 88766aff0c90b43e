#include "review/drift_html.h"

#include <cstdio>
#include <string>

#include "rig/app/fit/session_fit.h"
#include "rig/app/review/drift_report.h"

namespace rig::app::internal {
namespace {

std::string drift_number(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void drift_comparison_table(Html& h, const DriftReport& d) {
  h.open("table", {{"class", "drift-comparison"}}).open("thead").open("tr");
  for (const char* title : {"set", "", "before rms", "after rms", "after max |e|"})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& row : d.rows) {
    h.open("tr").element("td", row.set).element("td", row.when);
    for (const double v :
         {row.summary.before.rms, row.summary.after.rms, row.summary.after.max_abs})
      h.element("td", drift_number(v, 2), {{"class", "num"}});
    h.close("tr");
  }
  h.close("tbody").close("table");
}

}  // namespace

void section_drift(Html& h, const Report& report, const db::Store& store) {
  const auto d = drift_report(report.fit.result);
  const auto timeline = session_drift_timeline(store, report.session);
  if (!d && !timeline) return;
  h.open("section", {{"id", "drift"}}).element("h2", "Drift of the lab field");
  h.element("p", d ? d->statement : drift_statement(report.fit.result));
  if (const auto w = uncorrected_drift_warning(report.fit.result))
    h.element("p", "Warning: " + *w, {{"class", "warning"}});
  if (d && !d->rows.empty()) {
    drift_comparison_table(h, *d);
    h.element("p",
              "Without the correction: the same fit made again with --drift none (a refit, so "
              "that the row says what the calibration would have been with the drift left in).",
              {{"class", "note"}});
  }
  if (timeline)
    h.figure(drift_timeline_svg(*timeline),
             "The reference's variation, nT, each point the mean over its slice of the run (" +
                 std::to_string(timeline->samples) + " samples, " +
                 std::to_string(timeline->failures) + " failed reads, " +
                 std::to_string(timeline->gaps) + " gaps longer than " +
                 drift_number(timeline->max_gap_s, 1) +
                 " s or after a failed read, drawn as breaks); shaded: steps sampling.");
  h.close("section");
}

}  // namespace rig::app::internal
