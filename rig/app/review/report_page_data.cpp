#include "review/report_page_data.h"

#include <algorithm>
#include <string_view>
#include <unordered_map>

#include "common/digest.h"
#include "common/iso_time.h"
#include "rig/app/common/cancel.h"
#include "rig/app/review/sessions.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::app::internal {

namespace {

// Readings between two looks at the stop token: each costs a scan of the steps.
constexpr std::size_t kReadingsPerCheck = 256;

}  // namespace

PageData read_page_data(const Report& report, const db::Store& store, const std::stop_token& stop) {
  PageData data;
  const int64_t id = report.session.id;
  data.steps = store.steps(id);
  data.events = store.events(id);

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
  const std::vector<int> attempts = unstable_attempts(data.steps, data.events);
  for (std::size_t i = 0; i < data.step_views.size(); ++i)
    data.step_views[i].failed_attempts = attempts[i];
  // The field each reading measured: its carrier step's average, else any step of that label
  // (the first in plan order of either). One index of the steps by label, built once: a scan
  // of the steps per reading made a report of 10^5 readings take minutes (issue 25).
  std::unordered_map<std::string_view, const db::StepRecord*> by_label;
  by_label.reserve(data.steps.size());
  for (const auto& s : data.steps) {
    if (!s.mean_nT) continue;
    const auto [it, added] = by_label.try_emplace(s.label, &s);
    if (!added && s.phase == db::kCarrierPhase && it->second->phase != db::kCarrierPhase)
      it->second = &s;
  }
  throw_if_cancelled(stop);
  const auto& readings = report.fit.result.readings;
  data.directions.reserve(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) {
    if (i % kReadingsPerCheck == 0) throw_if_cancelled(stop);
    const auto it = by_label.find(readings[i].label);
    data.directions.push_back(it == by_label.end() ? std::nullopt : it->second->mean_nT);
  }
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

}  // namespace rig::app::internal
