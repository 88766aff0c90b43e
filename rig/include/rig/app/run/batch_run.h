// A batch run (issue 29): several sensors mounted in the rig profile's [[magnetometer]] slots,
// one run of the table, a session per sensor, grouped as a batch (db::BatchRecord).
//
//   parse_sensors / load_sensors_file  slot=SERIAL assignments, checked against the profile
//   create_batch_sessions              a session per sensor, and the batch grouping them
//   execute_batch_run                  drive the table once for all (resume: the same), then
//                                      fit each sensor's completed session
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/run/run.h"

namespace rig::app {

struct SensorAssignment {
  std::string slot;
  std::string serial;
};

// Empty when `serial` may name a sensor (1 to 64 printable characters, none of them a control
// character, ',' or '='); else why not.
std::string serial_problem(const std::string& serial);

// "slot1=SN1,slot2=SN2": each slot a [[magnetometer]] of the profile, once; each serial valid
// and once. Throws std::invalid_argument naming `source` (e.g. "--sensors") and the entry.
std::vector<SensorAssignment> parse_sensors(const std::string& text,
                                            const drivers::RigProfile& profile,
                                            const std::string& source = "--sensors");
// The same, one `slot=SERIAL` a line ('#' starts a comment); errors name file:line.
std::vector<SensorAssignment> load_sensors_file(const std::filesystem::path& path,
                                                const drivers::RigProfile& profile);

struct BatchSessions {
  int64_t batch_id = 0;
  std::vector<db::BatchMember> members;
};
// A session per sensor (`info` with each one's serial), and the batch; in one transaction.
BatchSessions create_batch_sessions(db::Store& store, const RunPlan& run, const SessionInfo& info,
                                    const std::vector<SensorAssignment>& sensors);

struct BatchSensorResult {
  std::string slot;
  std::string serial;
  int64_t session_id = 0;
  db::SessionStatus status = db::SessionStatus::kCreated;
  std::optional<std::string> reason;
  std::optional<Report> report;  // completed and fitted
};
struct BatchRunResult {
  int64_t batch_id = 0;
  procedures::RunOutcome outcome;  // the run's (the table's)
  std::vector<BatchSensorResult> sensors;
};

// Runs (or resumes) every step not yet stored, sampling each sensor of the batch; a sensor
// that stops answering drops out, said through the observer, and the others go on. Throws as
// execute_run does.
BatchRunResult execute_batch_run(db::Store& store, int64_t batch_id, const RunPlan& run,
                                 const RunSettings& settings, procedures::Operator& op,
                                 const procedures::StopRequest& stop, RunObserver& observer);

}  // namespace rig::app
