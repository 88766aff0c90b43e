// What `rig run`, `rig resume` and `rig demo` share on the terminal: progress on stderr (one
// line redrawn in place on a terminal, a plain line per stored step otherwise), the operator's
// prompts, SIGINT/SIGTERM, and how the run's end is printed.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "command.h"
#include "rig/app/run/run.h"

namespace rig::cli {

// A step's status line, by field, and how it fits a terminal of `columns`: the step, the state
// and the ETA always show; the phase, the label, the target, the measured attitude and the
// field go (in the reverse order) when the line would not fit; what is left is cut at the
// width, so that the line never wraps (issue 26). Without a width, every field.
struct StatusLine {
  std::string phase, step, label, target, state, at, field;
};
std::string fit_status_line(const StatusLine& line, const std::string& eta, int columns);

// On a terminal a ticker thread redraws the step's line every second, so that the ETA counts
// down during moves and settling too, between the engine's events; the line is fitted to the
// terminal's width, measured again after each SIGWINCH.
class ProgressPrinter final : public app::RunObserver {
 public:
  explicit ProgressPrinter(std::FILE* stream);
  ~ProgressPrinter() override;
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;
  void progress(const procedures::Progress& progress) override;
  void note(const std::string& message) override;
  // Stops the ticker and ends the open line: the run is over, what follows is its result.
  void finish();

 private:
  void close_line();
  void redraw();  // with the mutex held
  void tick(std::stop_token stop);
  int columns();  // the terminal's width, measured again after a SIGWINCH; 0 unknown

  std::FILE* stream_;
  bool terminal_;
  bool line_open_ = false;
  int columns_ = 0;
  struct sigaction old_winch_ {};
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::optional<StatusLine> step_line_;  // the open line
  double eta_seconds_ = 0;
  std::chrono::steady_clock::time_point eta_at_{};
  std::jthread ticker_;  // last: stopped and joined first
};

// Asks on stderr and reads the answer from stdin. The question goes through the printer, so
// that its progress line is closed and no redraw overwrites the prompt.
class TerminalOperator final : public procedures::Operator {
 public:
  explicit TerminalOperator(ProgressPrinter& printer) : printer_(printer) {}
  bool confirm(const procedures::Phase& phase) override;

 private:
  ProgressPrinter& printer_;
};

// Routes SIGINT, SIGTERM, SIGHUP and SIGQUIT to a StopRequest while alive (each with its own
// reason); restores the old handlers after.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

  const procedures::StopRequest& request() const { return stop_; }
  int last_signal() const;  // 0 when none came
  // 128 + the first signal (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP, 131 SIGQUIT); 130 without one
  // (the operator declined a prompt).
  int exit_status() const;

 private:
  procedures::StopRequest stop_;
  std::array<struct sigaction, 4> old_{};
};

// True when stdin is a terminal: someone can answer a prompt.
bool operator_present();

// The command that continues the session, with the options it was given: pasting it works.
std::string resume_command(const GlobalOptions& global, int64_t session_id, double time_scale,
                           bool yes);

// Prints the run's end: the report (stdout), or why it stopped and `hint` (stderr; with --json
// the session id and status on stdout). Returns the exit status: 0, 130 or 143 (SIGTERM).
int finish_run(const GlobalOptions& global, int64_t session_id, const app::RunResult& result,
               const StopOnSignals& signals, const std::string& hint);

}  // namespace rig::cli
