// What the HTML report needs from the store beyond the report model (report_html.cpp's first
// half): the session's steps and events on one time axis, the retries of each step, the field
// each reading measured, and the names and hash of the stored profile and procedure. Private
// to rig/app.
#pragma once

#include <optional>
#include <stop_token>
#include <string>
#include <unordered_map>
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
  int64_t session_id = 0;
  // Of the session's step_count steps, those the timeline needs: each with a time or stored
  // unstable (a run's: all), and the first 2 x kTableRows; positions[i] is steps[i]'s among all.
  std::vector<db::StepRecord> steps;
  std::vector<std::size_t> positions;
  std::size_t step_count = 0;
  std::vector<db::EventRecord> events;
  std::vector<StepView> step_views;
  std::vector<std::optional<double>> event_s;  // per event, since the same origin
  // The measured field of each label with one (the carrier step's average, else any step's;
  // the first in plan order of either), sensor frame: none for an import whose fit gives its
  // pairs, whose measured fields are the directions.
  std::unordered_map<std::string, solver::Vec3> field_by_label;
  bool fields_from_pairs = false;
  std::string profile_name, profile_sha256, procedure_name;

  // The field a reading of the fit measured (a DirectionOf of report_readings.h).
  std::optional<solver::Vec3> direction_of(const solver::ReadingResult& reading,
                                           const solver::ReadingPair* pair) const;
};

// Throws Cancelled (common/cancel.h) once `stop` is requested, between blocks of readings.
// Without `with_fields` (the readings' fields come with the fit's summary) field_by_label
// stays empty, and of an import's steps only those the timeline lists are read.
PageData read_page_data(const Report& report, const db::Store& store,
                        const std::stop_token& stop = {}, bool with_fields = true);

}  // namespace rig::app::internal
