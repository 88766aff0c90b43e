// The text renderer of the report model (rig/app/report.h): `rig fit`, `rig report`, `rig run`.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>

#include "rig/app/review/report.h"

namespace rig::cli {

// Which per-reading rows the text report prints: from `offset` (in the fit's order), at most
// `limit` (all when empty). The summaries are always of every reading.
struct ReadingRows {
  int64_t offset = 0;
  std::optional<int64_t> limit{};
};

// `store`: where the readings are when the report left them there (Report::readings_in_store),
// visited a block at a time.
void print_report_text(std::ostream& out, const app::Report& report, const ReadingRows& rows = {},
                       const db::Store* store = nullptr);

}  // namespace rig::cli
