// The summary stored with each fit (issue 25; db/fit_summaries.h): what the session page and
// the HTML report draw from the fit's readings (report_readings.h) for their first page,
// computed once when the fit is stored, so that a page of 10^6 readings reads one row instead
// of visiting them twice. Encoded as a versioned binary blob whose doubles are their bits: the
// page drawn from it is byte for byte the page drawn from the readings. A summary of another
// version, or one that does not decode, is ignored and the readings are read. Private to
// rig/app.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include "review/report_readings.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"
#include "rig/db/store.h"
#include "rig/solver/reading_columns.h"

namespace rig::app::internal {

// The encoding's version: a change of what is stored, or of how the page draws it from the
// readings (the grids' size, kTableRows, kWorstDrawn), is a new version.
inline constexpr int kFitSummaryVersion = 1;

// `readings` as read_report_readings gives them for the first page (offset 0, kTableRows).
std::vector<std::byte> encode_fit_summary(const ReportReadings& readings);
// The readings encoded, their density charts drawn again; none when the bytes do not decode.
std::optional<ReportReadings> decode_fit_summary(std::span<const std::byte> bytes);

// Computes the summary of fit `fit_id` of the session, as the page would read it, and stores it.
// `made`: the fit's per-reading results in memory, when the caller has them (the fit just made);
// `fitted`: the stored pairs they were made from, in their order (SessionFit::fitted).
void store_fit_summary(db::Store& store, int64_t session_id, int64_t fit_id,
                       std::span<const solver::ReadingResult> made = {},
                       const solver::ReadingColumns* fitted = nullptr);

// The report's readings for `page` from its fit's stored summary: none when the report's fit
// is not stored, holds its readings in memory, or has no summary this build understands. A page
// other than the first reads its rows from the store (as far as its last).
std::optional<ReportReadings> summarized_readings(const Report& report, const db::Store& store,
                                                  const ReadingPage& page,
                                                  const std::stop_token& stop);

}  // namespace rig::app::internal
