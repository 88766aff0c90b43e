#include "review/report_page_data.h"

#include <algorithm>
#include <unordered_map>

#include "common/digest.h"
#include "common/iso_time.h"
#include "review/report_density.h"
#include "rig/app/common/cancel.h"
#include "rig/app/review/sessions.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::app::internal {

namespace {

// Steps between two looks at the stop token.
constexpr std::size_t kStepsPerCheck = 1024;

bool session_is_import(const Report& report) { return report.session.source == "import"; }

}  // namespace

PageData read_page_data(const Report& report, const db::Store& store, const std::stop_token& stop,
                        bool with_fields) {
  PageData data;
  const int64_t id = report.session.id;
  data.session_id = id;
  data.events = store.events(id);
  // The field each reading measured: its carrier step's average, else any step of that label
  // (the first in plan order of either), from one index of the steps by label: a scan of the
  // steps per reading made a report of 10^5 readings take minutes (issue 25). An import's
  // labels are unique and its carrier step's average is its pair's measured field: a fit that
  // gives its pairs (stored compactly) needs no index.
  data.fields_from_pairs =
      session_is_import(report) && report.readings_in_store && report.fit.result.readings.empty();
  std::unordered_map<std::string, bool> from_carrier;  // whether the label's field is a carrier's
  const bool fields = with_fields && !data.fields_from_pairs;
  // The steps a block at a time (an import of 10^6 readings has 2 x 10^6), keeping those the
  // timeline needs: each with a time or stored unstable (every step of a run), and the first
  // it lists. An import's steps have no times and none is unstable: without the fields, the
  // first it lists are all it needs, and the session's count says how many there are.
  const bool listed_only = !fields && store.has_reading_blocks(id);
  const auto listed = static_cast<int64_t>(2 * kTableRows);
  store.visit_steps(
      id, 0, listed_only ? std::optional(listed) : std::nullopt, [&](const db::StepRecord& s) {
        if (data.step_count % kStepsPerCheck == 0) throw_if_cancelled(stop);
        if (fields && s.mean_nT) {
          const bool carrier = s.phase == db::kCarrierPhase;
          const auto [it, added] = from_carrier.try_emplace(s.label, carrier);
          if (added || (carrier && !it->second)) {
            data.field_by_label.insert_or_assign(s.label, *s.mean_nT);
            it->second = carrier;
          }
        }
        if (s.started || s.finished || s.unstable || data.step_count < 2 * kTableRows) {
          data.steps.push_back(s);
          data.positions.push_back(data.step_count);
        }
        ++data.step_count;
      });
  if (listed_only) data.step_count = static_cast<std::size_t>(report.session.steps);
  throw_if_cancelled(stop);

  // Time 0 is the first step's start or the first event, whichever came first.
  std::optional<double> origin;
  const auto earliest = [&](const std::optional<std::string>& time) {
    if (const auto t = time ? iso8601_seconds(*time) : std::nullopt)
      origin = std::min(origin.value_or(*t), *t);
  };
  for (const auto& s : data.steps) earliest(s.started);
  if (origin)  // events alone (an import) make no timeline
    for (const auto& e : data.events) earliest(e.time);
  for (std::size_t i = 0; i < data.steps.size(); ++i) {
    const db::StepRecord& s = data.steps[i];
    StepView v{i, {}, {}, 0};
    if (origin && s.started && s.finished) {
      const auto a = iso8601_seconds(*s.started), b = iso8601_seconds(*s.finished);
      if (a && b) v.start_s = *a - *origin, v.end_s = *b - *origin;
    }
    data.step_views.push_back(v);
  }
  for (const auto& e : data.events) {
    const auto t = iso8601_seconds(e.time);
    data.event_s.push_back(origin && t ? std::optional<double>(*t - *origin) : std::nullopt);
  }
  // Every step that can own an unstable event (one with a finish time) is among data.steps.
  const std::vector<int> attempts = unstable_attempts(data.steps, data.events);
  for (std::size_t i = 0; i < data.step_views.size(); ++i)
    data.step_views[i].failed_attempts = attempts[i];
  throw_if_cancelled(stop);
  const auto& session = report.session;
  if (session.rig_profile) {
    data.profile_sha256 = sha256_hex(*session.rig_profile);
    try {
      data.profile_name = drivers::parse_profile(*session.rig_profile, "stored profile").name;
    } catch (const std::exception&) {
      data.profile_name = "(the stored text does not parse)";
    }
  }
  if (session.procedure) {
    try {
      data.procedure_name =
          procedures::parse_procedure(*session.procedure, "stored procedure").name;
    } catch (const std::exception&) {
      data.procedure_name = "(the stored text does not parse)";
    }
  }
  return data;
}

std::optional<solver::Vec3> PageData::direction_of(const solver::ReadingResult& reading,
                                                   const solver::ReadingPair* pair) const {
  if (fields_from_pairs && pair) return pair->measured_nT;
  const auto it = field_by_label.find(reading.label);
  return it == field_by_label.end() ? std::nullopt : std::optional(it->second);
}

}  // namespace rig::app::internal
