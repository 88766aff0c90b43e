// How a run's figures read on every front end (the console, the live page, the reports): one
// function each, so that `rig run` and `rig serve` show the same text for the same number
// (issue 26).
#pragma once

#include <array>
#include <string>

#include "rig/db/store.h"
#include "rig/drivers/profile.h"

namespace rig::app {

// A duration left or spent: "2m12s", "0m05s", "1h02m" (rounded to the second).
std::string duration_text(double seconds);

// An angle in degrees with `decimals` places. A continuous axis' angle in [0, 360) (a heading
// of 1368 reads 288.00, -90 reads 270.00); a limited axis' as it is. Never "-0.00".
std::string angle_text(double deg, const drivers::AxisLimits& limits, int decimals = 2);

// The axes of the profile a session ran with (its stored text), to show its angles by; every
// axis limited (shown as it is) for a session without one (an import) or whose stored profile
// no longer parses.
std::array<drivers::AxisLimits, 3> session_axes(const db::SessionRecord& session);

// "(288.00, 0.00, 45.00)": the three axes, outer to inner, each by angle_text.
std::string attitude_text(const drivers::Attitude& attitude,
                          const std::array<drivers::AxisLimits, 3>& limits, int decimals = 2);
// "288.00 0.00 45.00": the same, as the web pages' tables show them.
std::string angles_text(const solver::Attitude& attitude,
                        const std::array<drivers::AxisLimits, 3>& limits, int decimals = 2);

}  // namespace rig::app
