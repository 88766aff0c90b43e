// A run as it goes, read from the store by another process (WAL lets a reader in while
// `rig run` writes): what the live page of rig serve shows. Everything comes from what the run
// has committed and from its stored procedure and profile, planned again here, so the reader
// needs no line to the running process.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/review/sessions.h"
#include "rig/db/store.h"
#include "rig/drivers/profile.h"

namespace rig::app {

struct LiveStep {  // a planned step not stored yet: where the table goes next
  std::string phase;
  std::string label;
  solver::Attitude commanded;
};

struct LiveRun {
  SessionSummary summary;
  bool running = false;   // status running: more steps may come
  int planned_steps = 0;  // the plan's steps (0 when the session has no plan: an import)
  // Wall time since the run (its latest resume) started, homing and prompts included: to now
  // while it runs, else to its last event.
  std::optional<double> elapsed_s;
  // What the plan estimates for the steps to come, scaled by how long the stored steps took
  // against their estimates (procedures::scaled_estimate_s, as the console), less the time
  // since the last step ended; none without a plan or before the first step.
  std::optional<double> eta_s;
  std::optional<LiveStep> next;
  std::array<drivers::AxisLimits, 3> axes{};  // the session's (session_axes), to show angles by
  std::optional<db::StepRecord> last_step;
  std::vector<db::Sample> last_samples;  // of the last step, at most kLiveSamples
  std::vector<db::EventRecord> events;   // the latest, at most kLiveEvents, oldest first
  std::string coverage_svg;  // the measured field directions so far, equal-area map (rig::plot)
  // The reference magnetometer's variation so far (issue 28: drift_timeline_svg); empty when
  // the run logs no reference.
  std::string drift_svg;
};

inline constexpr std::size_t kLiveSamples = 20;
inline constexpr std::size_t kLiveEvents = 20;

// Throws db::NotFound.
LiveRun live_run(const db::Store& store, int64_t session_id);

// {"session": session_json, "running", "planned_steps", "stored_steps", "completed_steps",
//  "elapsed_s", "eta_s", "elapsed_text", "eta_text" (duration_text: "2m12s"), "next", "last_step":
//  step_json, "last_commanded_text", "last_samples", "events", "coverage_svg", "drift_svg"}; next's
//  "commanded_text" and "last_commanded_text" are the angles as the page shows them
//  (angles_text).
nlohmann::json live_run_json(const LiveRun& live);

}  // namespace rig::app
