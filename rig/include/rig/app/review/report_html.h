// The HTML renderer of the report model (`rig report ID --format html -o FILE`): one
// self-contained page, inline CSS and SVG figures (rig::plot), no script, font or image from
// anywhere, laid out for A4 when printed. Every text a user gave (sensor, operator, notes,
// labels, the procedure and profile texts, the verdict's reasons) is escaped by construction.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "rig/app/fit/fits.h"
#include "rig/app/review/report.h"
#include "rig/db/store.h"

namespace rig::app {

// What was decided about a fit, when the caller shows another than the stored one
// (db::FitRecord::status and reasons, which the page shows by default).
struct ReportVerdict {
  std::string status;  // "accepted", "rejected", "candidate"; anything else is shown as given
  std::vector<std::string> reasons;
};

// The id attributes of the page's sections, in their order: stable, so that links
// (report.html#coverage) and tests can name them.
inline constexpr std::array<std::string_view, 7> kReportHtmlSections = {
    "verdict", "errors", "residuals", "coverage", "parameters", "timeline", "provenance"};
// The sections that hold an <svg> figure when the fit and the session have its data (errors
// and coverage for any fit with readings, residuals for vector references, timeline for runs).
inline constexpr std::array<std::string_view, 4> kReportHtmlFigureSections = {
    "errors", "residuals", "coverage", "timeline"};

// Which rows of the per-reading table a page lists beside the worst readings (the figures
// and summaries are of every reading whatever the page): from `offset` in the fit's order, at
// most `limit`. `link` is the way to another page for a front end with links (rig serve:
// "/sessions/1?fit=2&", to which reading_offset= and reading_limit= are added); without one,
// the page names the command line's --offset and --limit.
struct ReadingPage {
  int64_t offset = 0;
  int64_t limit = 50;
  std::string link{};
};

// The page for `report`. Its verdict is `verdict` when given, else the fit's stored status,
// reasons and acceptance. Reads the session's steps and events from `store` (the timeline, the
// retries, and the measured field directions the coverage map shows). `software_version` is
// the rig that renders the page (the session's own tool_version is shown beside it). Throws
// db::NotFound when the session is no longer in the store.
std::string render_report_html(const Report& report, const db::Store& store,
                               const std::optional<ReportVerdict>& verdict,
                               const std::string& software_version, const ReadingPage& page = {});

// The same report for a page of another front end (rig serve's session page): the sections
// alone, in kReportHtmlSections order, and the stylesheet they are drawn with. Throws
// Cancelled (common/cancel.h) once `stop` is requested (a client gone, a server stopping).
std::string render_report_sections(const Report& report, const db::Store& store,
                                   const std::optional<ReportVerdict>& verdict,
                                   const std::string& software_version,
                                   const ReadingPage& page = {}, const std::stop_token& stop = {});
std::string report_html_css();

// The class (in report_html_css) that colours a fit by its standing: green accepted, a
// warning colour for accepted with its gates overridden, red rejected, amber candidate.
std::string standing_class(FitStanding standing);

}  // namespace rig::app
