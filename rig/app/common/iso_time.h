// The store's times (UTC ISO-8601, db::utc_now_iso8601) as numbers, for durations: the
// report's timeline and the live run's ETA (private to rig/app).
#pragma once

#include <optional>
#include <string>

namespace rig::app {

// "2026-12-14T08:05:48.123Z" (also without the fraction) -> seconds since 1970; nullopt for
// any other form.
std::optional<double> iso8601_seconds(const std::string& text);

// Now, in the same seconds.
double now_seconds();

}  // namespace rig::app
