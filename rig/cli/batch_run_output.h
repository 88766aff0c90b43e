// `rig run PROC --sensors ...` and `rig resume` of a batch's session (issue 29): the batch's
// sessions made, the run driven once, and one row per sensor at the end.
#pragma once

#include <vector>

#include "command.h"
#include "rig/app/run/batch_run.h"
#include "run_output.h"

namespace rig::cli {

// Runs a new batch of `sensors` (their sessions made here) or resumes `batch_id`.
int run_batch(const GlobalOptions& global, db::Store& store, const app::RunPlan& run,
              const app::SessionInfo& info, const std::vector<app::SensorAssignment>& sensors,
              bool yes, double time_scale, StopOnSignals& signals);
int resume_batch(const GlobalOptions& global, db::Store& store, int64_t batch_id,
                 const app::RunPlan& run, const app::RunSettings& settings, StopOnSignals& signals);

}  // namespace rig::cli
