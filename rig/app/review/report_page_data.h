// What the HTML report needs from the store beyond the report model (report_html.cpp's first
// half): the session's steps and events on one time axis, the retries of each step, the field
// each reading measured, and the names and hash of the stored profile and procedure. Private
// to rig/app.
#pragma once

#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "rig/app/review/report.h"
#include "rig/db/store.h"

namespace rig::app::internal {

struct StepView {
  std::size_t step = 0;           // index into PageData::steps
  std::optional<double> start_s;  // since the session's first recorded time
  std::optional<double> end_s;
  int failed_attempts = 0;  // "unstable" events recorded with the step
};

struct PageData {
  std::vector<db::StepRecord> steps;
  std::vector<db::EventRecord> events;
  std::vector<StepView> step_views;
  std::vector<std::optional<double>> event_s;  // per event, since the same origin
  // Per reading of the fit (same order): the measured field, sensor frame.
  std::vector<std::optional<solver::Vec3>> directions;
  std::string profile_name, profile_sha256, procedure_name;
};

// Throws Cancelled (common/cancel.h) once `stop` is requested, between blocks of readings.
PageData read_page_data(const Report& report, const db::Store& store,
                        const std::stop_token& stop = {});

}  // namespace rig::app::internal
