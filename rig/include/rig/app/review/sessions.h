// What is stored (`rig sessions`, `rig show`): every kind of session counted the same way,
// from its steps, whether imported, run, interrupted, single-phase or a plane scan.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/review/report.h"
#include "rig/db/store.h"

namespace rig::app {

struct SessionSummary {
  db::SessionRecord record;
  int steps = 0;  // planned or imported, any status
  int steps_completed = 0;
  int readings = 0;  // completed steps with a field (vector or total)
  int pairs = 0;     // reference/carrier pairs, what the paired models fit
  // "The" fit (the accepted one, else the latest) and a newer one beside an accepted fit.
  SessionFits fits;
  std::optional<int64_t> latest_fit;
  std::optional<std::string> latest_fit_model;
  // The latest fit's after-compensation RMS of its fit set; none for a fit that has no
  // correction to judge (an orthogonality fit gives C, not corrected readings).
  std::optional<double> latest_fit_after_rms_nT;
  std::vector<std::string> tags;  // in name order (rig tag)
};

struct SessionDetail {
  SessionSummary summary;
  std::vector<db::StepRecord> steps;
};

// Which steps of a session to show: from `offset` in plan order, at most `limit`.
struct StepPage {
  int64_t offset = 0;
  std::optional<int64_t> limit{};
};

std::vector<SessionSummary> list_sessions(const db::Store& store);
SessionSummary session_summary(const db::Store& store, int64_t session_id);  // db::NotFound
SessionSummary session_summary(const db::Store& store, db::SessionRecord record);

// The id in `store` of the session a person named: a number is its id there, a UUID finds it
// in any store (the rig's own or the central one). Throws db::NotFound for a UUID the store
// does not have, std::invalid_argument for text that is neither.
int64_t find_session(const db::Store& store, const std::string& id_or_uuid);
// The summary and the page's steps, in memory (for a page; a whole listing streams with
// visit_session_steps).
SessionDetail show_session(const db::Store& store, int64_t session_id, const StepPage& page = {});
void visit_session_steps(const db::Store& store, int64_t session_id, const StepPage& page,
                         const std::function<void(const db::StepRecord&)>& visit);

// The JSON renderers; the text ones are the command line's.
nlohmann::json session_json(const SessionSummary& summary);
nlohmann::json session_detail_json(const SessionDetail& detail);
nlohmann::json step_json(const db::StepRecord& step);

// The samples taken at the session's steps that are not a step's reading (a block taken again,
// one cut short by a stop or a fault; db/set_aside_blocks.h), counted, and said in a line for
// `rig show` (empty when there are none).
struct SetAsideCount {
  int64_t blocks = 0;
  int64_t samples = 0;
};
SetAsideCount set_aside_count(const db::Store& store, int64_t session_id);
std::string set_aside_text(const SetAsideCount& count);

// Per step, how many of its sampling attempts were unstable (its retries, and one more when it
// was stored unstable all the same): the engine
// records each as an "unstable" event right after the step is stored and before the next one
// starts, so an event belongs to the step that finished last before it. `steps` in plan order
// (a page of them: the events after the page's last step but before the next started belong to
// that next step, so pass one step beyond the page when there is one).
std::vector<int> unstable_attempts(const std::vector<db::StepRecord>& steps,
                                   const std::vector<db::EventRecord>& events);

}  // namespace rig::app
