// The only place where errors become exit statuses (DESIGN.md, "Conventions"):
//   0 success, 1 runtime or device failure, 2 bad input or usage, 3 turntable fault or e-stop,
//   130 interrupted (Ctrl-C).
#pragma once

#include <exception>

namespace rig::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitDeviceFault = 3;
inline constexpr int kExitInterrupted = 130;

// Prints "rig: <message>" to stderr and returns the status for the exception in flight.
int report_current_exception() noexcept;

}  // namespace rig::cli
