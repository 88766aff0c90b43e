// The only place where errors become exit statuses (DESIGN.md, "Conventions"):
//   0 success, 1 runtime or device failure, 2 bad input or usage, 3 turntable fault or e-stop,
//   130 interrupted (Ctrl-C), 143 terminated (SIGTERM).
#pragma once

#include <exception>
#include <string>

namespace rig::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitDeviceFault = 3;
inline constexpr int kExitInterrupted = 130;
inline constexpr int kExitTerminated = 143;

// How errors are shown: "rig: <message>" on stderr, or with --json {"error": ..., "exit": N}
// on stdout, so that a program reading stdout always gets one JSON object.
void set_json_errors(bool json) noexcept;

// Shows `message` as an error and returns `status`.
int fail(int status, const std::string& message) noexcept;

// Shows the exception in flight and returns its status.
int report_current_exception() noexcept;

}  // namespace rig::cli
