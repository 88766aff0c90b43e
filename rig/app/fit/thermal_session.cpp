#include "fit/thermal_session.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "rig/procedures/temperature_points.h"
#include "rig/solver/thermal_fit.h"

namespace rig::app {
namespace {

using Temperatures = std::map<std::pair<std::string, std::string>, double>;  // (phase, label)

Temperatures temperatures_of(const db::Store& store, int64_t session_id) {
  Temperatures out;
  for (const auto& t : store.step_temperatures(session_id)) out[{t.phase, t.label}] = t.mean_C;
  return out;
}

// T and the point of one reading; NaN without a temperature when none is needed.
void set_temperature(const Temperatures& temperatures, int64_t session_id, const std::string& phase,
                     bool need, solver::ThermalReading& r) {
  const auto it = temperatures.find({phase, r.label});
  if (it == temperatures.end()) {
    if (need)
      throw std::invalid_argument("session " + std::to_string(session_id) + " step " + phase + " " +
                                  r.label +
                                  " has no temperature: its magnetometer reported none, so the "
                                  "thermal model cannot use it");
    r.temperature_c = r.point_c = std::nan("");
    return;
  }
  r.temperature_c = it->second;
  r.point_c = procedures::label_point(r.label).value_or(std::round(it->second));
}

}  // namespace

std::vector<solver::ThermalReading> thermal_pairs(const db::Store& store, int64_t session_id,
                                                  const std::vector<solver::ReadingPair>& pairs,
                                                  bool need_temperature) {
  const Temperatures temperatures = temperatures_of(store, session_id);
  std::vector<solver::ThermalReading> out;
  for (const auto& p : pairs) {
    if (!p.reference_nT)
      throw std::invalid_argument("session " + std::to_string(session_id) + " reading " + p.label +
                                  " has a scalar reference: the thermal model needs vectors");
    solver::ThermalReading r;
    r.reference_nT = *p.reference_nT;
    r.measured_nT = p.measured_nT;
    r.label = p.label;
    r.set = p.set;
    set_temperature(temperatures, session_id, std::string(db::kCarrierPhase), need_temperature, r);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<solver::ThermalReading> thermal_oriented(
    const db::Store& store, int64_t session_id, const std::string& phase,
    const std::vector<solver::OrientedReading>& readings, const solver::Vec3& lab_field_nT,
    bool need_temperature) {
  const Temperatures temperatures = temperatures_of(store, session_id);
  std::vector<solver::ThermalReading> out;
  for (const auto& o : readings) {
    solver::ThermalReading r;
    // The lab field as it was at the step: the site's plus the variation the reference
    // magnetometer logged (drift_reference.h), zero when no drift correction applies.
    r.reference_nT = o.rotation.transpose() * (lab_field_nT + o.lab_variation_nT);
    r.measured_nT = o.measured_nT;
    r.label = o.label;
    r.set = o.set;
    set_temperature(temperatures, session_id, phase, need_temperature, r);
    out.push_back(std::move(r));
  }
  return out;
}

void add_test_session(int64_t other_id, std::vector<solver::ThermalReading> other,
                      solver::FitResult& result) {
  std::vector<double> before, after;
  for (const auto& r : result.readings)
    if (r.set == solver::ReadingSet::kTest) {
      before.push_back(r.before_nT);
      after.push_back(r.after_nT);
    }
  const std::size_t own = before.size();
  for (auto& r : other) {
    r.label = "session " + std::to_string(other_id) + " " + r.label;
    r.set = solver::ReadingSet::kTest;
    result.readings.push_back(solver::evaluate_reading(result, r));
    before.push_back(result.readings.back().before_nT);
    after.push_back(result.readings.back().after_nT);
  }
  result.test_set = solver::SetSummary{solver::summarize(before), solver::summarize(after)};
  std::string note = "test set: session " + std::to_string(other_id) + "'s " +
                     std::to_string(other.size()) + " readings (--test-session)";
  if (own) note += " and this session's " + std::to_string(own) + " test readings";
  if (result.thermal) note += ", each corrected at its own temperature";
  result.warnings.push_back(note);
}

}  // namespace rig::app
