// A summary stored with each fit (issue 25; schema v14): what the session page and the HTML
// report draw from the fit's readings, computed once when the fit is stored. The store keeps it
// opaque: its encoding and version are rig/app's (review/report_summary.cpp). Deleted with its
// fit (a foreign key ON DELETE CASCADE). The central store does not carry summaries yet: there
// a fit has none and the page reads its readings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "rig/db/store.h"

namespace rig::db {

struct StoredFitSummary {
  int version = 0;
  std::vector<std::byte> bytes;
};

// Stores (or replaces) the summary of fit `fit_id`, in one transaction or inside the caller's.
// Throws Error for an unknown fit (the foreign key); does nothing on the central store.
void put_fit_summary(Store& store, int64_t fit_id, int version, std::span<const std::byte> bytes);
// The fit's summary, none for a fit stored without one (or on the central store).
std::optional<StoredFitSummary> fit_summary(const Store& store, int64_t fit_id);

}  // namespace rig::db
