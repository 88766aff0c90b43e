// Running a procedure on a rig, and resuming it: what `rig run`, `rig resume` and `rig demo`
// (and later the web front end) share. The caller owns the terminal or the page: it answers the
// operator's prompts, turns signals into a StopRequest and shows the observer's progress.
//
//   plan_run / plan_resume  check everything before the database or the rig is touched
//   create_run_session      the session row with the profile and procedure as run
//   execute_run             drive the devices through the remaining steps; on completion fit
//                           the procedure's model and return the report
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "rig/app/review/report.h"
#include "rig/db/store.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"
#include "rig/procedures/run_engine.h"

namespace rig::app {

// Told what happens during a run; called on the run's thread.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void progress(const procedures::Progress& progress) = 0;
  // Something a person should know that is not a result (a resumed session, nothing to fit).
  virtual void note(const std::string& message) = 0;
};

struct RunSettings {
  bool unattended = false;  // confirm every prompt (--yes)
  double time_scale = 1.0;  // the simulator's --speed
  // resume --force: take over a lease of another host whose heartbeat went stale. A lease
  // held by a live process on this host is never taken over.
  bool take_over_stale_lease = false;
};

struct RunPlan {
  procedures::Procedure procedure;
  procedures::Plan plan;
  drivers::RigProfile profile;
};

// Throws std::invalid_argument when a phase asks the operator and nobody can answer.
void require_operator(const procedures::Plan& plan, bool someone_can_answer);

RunPlan plan_run(const std::filesystem::path& procedure_file, const drivers::RigProfile& profile);

struct SessionInfo {
  std::string sensor;         // empty: unspecified
  std::string operator_name;  // empty: unspecified
  std::string notes;
  std::string source_file;  // the procedure file as named
  std::string tool_version;
};
int64_t create_run_session(db::Store& store, const RunPlan& run, const SessionInfo& info);

// The stored procedure of an interrupted session, planned against `profile`. Refuses a session
// that was not run, is completed, is driven by a live process on this host, or ran with another
// profile (unless `force`). Records a "resumed" event.
RunPlan plan_resume(db::Store& store, int64_t session_id, const drivers::RigProfile& profile,
                    bool force, RunObserver& observer);

// Connects to the rig of `profile` and reads it once (procedures::check_rig), so that a rig
// that cannot be reached fails (drivers::ConnectionError, naming host:port) before a session
// is created or resumed. A batch's: every one of `slots` (the profile's [[magnetometer]]
// names) connected and read once, an error naming the slot ("magnetometer slot3: ...").
void check_rig_reachable(const drivers::RigProfile& profile,
                         const std::vector<std::string>& slots = {});

struct RunResult {
  procedures::RunOutcome outcome;
  std::optional<Report> report;  // completed and fitted
};

// Holds the session's run lease throughout (db::LeaseHeld when another process holds it).
// Throws procedures::DeviceStop after a device failure (the session is interrupted and the
// turntable stopped by then), std::invalid_argument / solver::DataError when the final fit
// cannot be made.
RunResult execute_run(db::Store& store, int64_t session_id, const RunPlan& run,
                      const RunSettings& settings, procedures::Operator& op,
                      const procedures::StopRequest& stop, RunObserver& observer);

// What execute_run is made of, and a batch's run too (batch_run.h): drive the remaining steps
// under the session's lease (a batch: the first sensor's session, so one run drives the table),
// the controller's watchdog fed; then fit a completed session (none when it has nothing to fit).
// A batch's sensors are read through `bus` (member i: (*batch)[i]).
struct BatchDevices {
  procedures::BatchSensors& sensors;
  drivers::MagnetometerBus& bus;
};
procedures::RunOutcome drive_run(db::Store& store, int64_t session_id, const RunPlan& run,
                                 const RunSettings& settings, procedures::Operator& op,
                                 const procedures::StopRequest& stop, RunObserver& observer,
                                 std::optional<BatchDevices> batch);
std::optional<Report> fit_after_run(db::Store& store, int64_t session_id, const RunPlan& run,
                                    RunObserver& observer);

}  // namespace rig::app
