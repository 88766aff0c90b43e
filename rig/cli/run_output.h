// What `rig run`, `rig resume` and `rig demo` share on the terminal: progress on stderr (one
// line redrawn in place on a terminal, a plain line per stored step otherwise), the operator's
// prompts, SIGINT/SIGTERM, and how the run's end is printed.
#pragma once

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>

#include "command.h"
#include "rig/app/run.h"

namespace rig::cli {

class ProgressPrinter final : public app::RunObserver {
 public:
  explicit ProgressPrinter(std::FILE* stream);
  void progress(const procedures::Progress& progress) override;
  void note(const std::string& message) override;

 private:
  void close_line();

  std::FILE* stream_;
  bool terminal_;
  bool line_open_ = false;
};

// Asks on stderr and reads the answer from stdin.
class TerminalOperator final : public procedures::Operator {
 public:
  bool confirm(const procedures::Phase& phase) override;
};

// Routes SIGINT and SIGTERM to a StopRequest while alive; restores the old handlers after.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

  const procedures::StopRequest& request() const { return stop_; }
  int last_signal() const;  // 0 when none came

 private:
  procedures::StopRequest stop_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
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
