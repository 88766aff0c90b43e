// What `rig run`, `rig resume` and `rig demo` share: the operator at the terminal, Ctrl-C,
// turning a plan into the engine's phases, and the fit and report at the end.
#pragma once

#include <csignal>
#include <string>
#include <vector>

#include "command.h"
#include "rig/db/store.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/run_engine.h"

namespace rig::cli {

// Asks on stderr and reads the answer from stdin.
class TerminalOperator final : public procedures::Operator {
 public:
  bool confirm(const procedures::Phase& phase) override;
};

// Routes SIGINT and SIGTERM to a StopRequest while alive; restores the old handlers after.
class StopOnSignals {
 public:
  explicit StopOnSignals(procedures::StopRequest& stop);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Refuses (exit 2) a run whose phases ask the operator when nobody can answer.
void require_operator(const procedures::Plan& plan, bool unattended);

struct RunSettings {
  bool unattended = false;
  double time_scale = 1.0;
};

// Connects to the rig of `profile` and reads it once (procedures::check_rig), so that a rig
// that cannot be reached fails (exit 1, naming host:port) before a session is created.
void check_rig_reachable(const drivers::RigProfile& profile);

// Drives the devices of `profile` through the session's remaining steps, then, when the run
// completed, fits the procedure's model and prints the report. Returns the exit status.
int execute_run(const GlobalOptions& global, db::Store& store, int64_t session_id,
                const procedures::Procedure& procedure, const procedures::Plan& plan,
                const drivers::RigProfile& profile, const RunSettings& settings);

std::string host_name();

// The event naming the process that drives a session ("pid N on HOST").
inline constexpr const char* kProcessEvent = "process";
std::string process_identity();
// True when the session's last driving process runs on this host and is still alive.
bool driven_by_live_process(const db::Store& store, int64_t session_id);

}  // namespace rig::cli
