#include "rig/app/fit/session_fit.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <sstream>
#include <stdexcept>

#include "fit/drift_reference.h"
#include "fit/sensor_frame.h"
#include "fit/thermal_session.h"
#include "rig/app/common/text_escape.h"
#include "rig/drivers/kinematics.h"
#include "rig/procedures/plane_scan.h"
#include "rig/procedures/revisits.h"
#include "rig/solver/coverage.h"
#include "rig/solver/orthogonality.h"
#include "rig/solver/thermal_fit.h"

namespace rig::app {
namespace {

using solver::Model;

// The paper's eq. 15 takes F as the true field. A paired fit's F is this sensor's own reading
// without the carrier, which already contains C: its A is the carrier's K alone, and A C^-1
// removes C once too often. Said in the report rather than silently changing the paper's
// decomposition, because an imported reference may come from an independent instrument.
constexpr const char* kPairedDecompositionNote =
    "K = A C^-1 follows eq. 15, which takes the reference F as the true field. If the reference "
    "readings are this sensor's own (a paired run), they contain C already and the carrier's K "
    "is A itself; fit the carrier phase with --model attitude to separate C, K and Fc exactly";

std::string name_of(int64_t session_id) { return "session " + std::to_string(session_id); }

// A revisit's step measures the drift (drift_revisits.cpp), it is not an attitude to fit.
bool usable(const db::StepRecord& step) {
  return step.status == db::StepStatus::kCompleted && step.mean_nT.has_value() &&
         !procedures::parse_revisit_label(step.label);
}

// The phases with usable readings, in plan order.
std::vector<std::string> phases_of(const std::vector<db::StepRecord>& steps) {
  std::vector<std::string> names;
  for (const auto& step : steps)
    if (usable(step) && std::find(names.begin(), names.end(), step.phase) == names.end())
      names.push_back(step.phase);
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// The requested phase, else `preferred` when the session has it, else its only phase.
std::string choose_phase(const std::vector<db::StepRecord>& steps, int64_t session_id,
                         const std::optional<std::string>& requested, std::string_view preferred) {
  const auto names = phases_of(steps);
  const auto has = [&](std::string_view n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  if (requested) {
    if (!has(*requested))
      throw std::invalid_argument(name_of(session_id) + " has no readings in phase '" + *requested +
                                  "' (its phases: " + joined(names) + ")");
    return *requested;
  }
  if (has(preferred)) return std::string(preferred);
  if (names.size() == 1) return names.front();
  throw std::invalid_argument(name_of(session_id) + " has phases " + joined(names) +
                              ": choose one with --phase");
}

// The encoders' angles when the rig reported them: they are where the sensor really was.
solver::Mat3 rotation_of(const db::StepRecord& step, const SensorFrame& frame) {
  return frame.rotation(step.measured.value_or(step.commanded));
}

std::vector<solver::OrientedReading> oriented_readings(const std::vector<db::StepRecord>& steps,
                                                       const std::string& phase,
                                                       const SensorFrame& frame) {
  std::vector<solver::OrientedReading> out;
  for (const auto& step : steps) {
    if (step.phase != phase || !usable(step)) continue;
    out.push_back({step.label, step.set, step.commanded, rotation_of(step, frame), *step.mean_nT});
  }
  return out;
}

// The profile stored with a run. An import has none, and borrows none (issue 12): the shipped
// profile's chain and lab field are another rig's facts, not this session's.
std::optional<drivers::RigProfile> stored_profile(const db::SessionRecord& session) {
  if (!session.rig_profile) return std::nullopt;
  return drivers::parse_profile(*session.rig_profile, name_of(session.id) + " rig profile");
}

std::optional<drivers::KinematicChain> known_chain(const FitRequest& request,
                                                   const db::SessionRecord& session) {
  if (request.chain) return *request.chain;
  if (const auto profile = stored_profile(session)) return profile->kinematics;
  return std::nullopt;
}

// The drift correction rotates the lab-frame variation into the sensor frame: a session that
// ran has the chain; an import has no reference samples, and needs none.
drivers::KinematicChain drift_chain(const FitRequest& request, const db::SessionRecord& session) {
  return known_chain(request, session).value_or(drivers::KinematicChain{});
}

drivers::KinematicChain chain_for(const FitRequest& request, const db::SessionRecord& session) {
  if (const auto chain = known_chain(request, session)) return *chain;
  throw std::invalid_argument(name_of(session.id) +
                              " was imported: it has no rig profile, so its kinematic chain is "
                              "unknown; give --chain outer,middle,inner (e.g. +z,+x,+y)");
}

solver::LabField estimated_lab_field(const db::Store& store, const FitRequest& request,
                                     std::optional<solver::LabFieldEstimate>* estimate) {
  const int64_t id = *request.lab_field.from_session;
  const db::SessionRecord session = store.session(id);
  const auto steps = store.steps(id);
  const std::string phase = choose_phase(steps, id, std::nullopt, db::kReferencePhase);
  const SensorFrame frame = sensor_frame(store, session, chain_for(request, session));
  const auto readings = oriented_readings(steps, phase, frame);
  *estimate = solver::estimate_lab_field(
      readings, name_of(id) + " " + phase + " phase (" +
                    counted(static_cast<long long>(readings.size()), "reading") + ", chain " +
                    frame.text() + ")");
  return (*estimate)->lab_field;
}

solver::LabField lab_field_for(const db::Store& store, const FitRequest& request,
                               const db::SessionRecord& session,
                               std::optional<solver::LabFieldEstimate>* estimate) {
  if (request.lab_field.given_nT) return {*request.lab_field.given_nT, {0, 0, 0}, "--lab-field"};
  if (request.lab_field.from_session) return estimated_lab_field(store, request, estimate);
  const auto profile = stored_profile(session);
  if (!profile)
    throw std::invalid_argument(name_of(session.id) +
                                " was imported: it has no rig profile, so no lab field comes with "
                                "it; give --lab-field X,Y,Z (nT, table frame) or --lab-field-from "
                                "SESSION");
  if (!profile->site)
    throw std::invalid_argument("rig profile '" + profile->name +
                                "' states no [site] lab_field: give --lab-field X,Y,Z (nT, table "
                                "frame) or --lab-field-from SESSION");
  return {profile->site->lab_field_nT, profile->site->uncertainty_nT,
          "profile '" + profile->name + "' [site]"};
}

void use_orthogonality_from(const db::Store& store, int64_t session_id,
                            solver::FitOptions* options) {
  const auto fits = store.fits(session_id);
  for (auto it = fits.rbegin(); it != fits.rend(); ++it) {
    if (it->result.model != Model::kOrthogonality || !it->result.orthogonality) continue;
    options->orthogonality = it->result.orthogonality->C;
    options->orthogonality_source = name_of(session_id) + " fit " + std::to_string(it->id);
    return;
  }
  throw std::invalid_argument(name_of(session_id) +
                              " has no orthogonality fit: make one with `rig fit " +
                              std::to_string(session_id) + " --model orthogonality`");
}

// The phase holding the plane scans: the requested one, else the only phase with scan labels,
// else the reference phase (the sensor without the carrier) when several have them.
std::string scan_phase(const std::vector<db::StepRecord>& steps, int64_t session_id,
                       const std::optional<std::string>& requested) {
  std::vector<db::StepRecord> scans;
  for (const auto& step : steps)
    if (usable(step) && procedures::parse_scan_label(step.label)) scans.push_back(step);
  if (scans.empty())
    throw std::invalid_argument(name_of(session_id) +
                                " has no plane-scan readings (labels scan-x-f000, ...): run a "
                                "procedure with [[generate]] kind = \"plane-scan\"");
  return choose_phase(scans, session_id, requested, db::kReferencePhase);
}

solver::FitResult fit_plane_scans(const std::vector<db::StepRecord>& steps, int64_t session_id,
                                  const std::optional<std::string>& requested_phase) {
  const auto started = std::chrono::steady_clock::now();
  const std::string phase = scan_phase(steps, session_id, requested_phase);
  std::map<char, solver::PlaneScan> by_axis;
  for (const auto& step : steps) {
    if (step.phase != phase || !usable(step)) continue;
    const auto point = procedures::parse_scan_label(step.label);
    if (!point) continue;
    solver::PlaneScan& scan = by_axis[point->axis];
    scan.rotation_axis = point->axis;
    scan.samples.push_back({point->angle_deg, *step.mean_nT, point->backward});
  }
  std::vector<solver::PlaneScan> scans;
  for (auto& [axis, scan] : by_axis) scans.push_back(std::move(scan));
  const solver::OrthogonalityResult result = solver::fit_orthogonality(scans);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solver::orthogonality_fit_result(result, seconds);
}

// As columns, held once: a fit of 10^6 pairs (issue 25).
solver::ReadingColumns pairs_of(const db::Store& store, int64_t session_id, bool include_unstable,
                                db::PairSource* source) {
  auto pairs = store.reading_columns(session_id, include_unstable, source);
  drop_revisit_pairs(pairs);
  if (pairs.empty())
    throw std::invalid_argument(name_of(session_id) +
                                " has no reference/carrier pairs to fit: a single-phase session "
                                "fits with --model attitude");
  return pairs;
}

// The sensor's own calibration on the reference phase, composed after the carrier fit.
// The sensor's fit sees the lab field through the reference's variation (issue 28), as the
// attitude model does.
void compose_sensor(const db::Store& store, const db::SessionRecord& session,
                    const FitRequest& request, const std::vector<db::StepRecord>& steps,
                    const std::vector<solver::ReadingPair>& pairs, const SensorFrame& frame,
                    const solver::FitOptions& options, solver::FitResult* carrier) {
  const int64_t session_id = session.id;
  const Model sensor_model = *request.compose;
  solver::FitOptions sensor_options = options;
  sensor_options.model = sensor_model;
  sensor_options.orthogonality.reset();
  const std::string phase(db::kReferencePhase);
  auto readings = oriented_readings(steps, phase, frame);
  const DriftOutcome drift = vary_lab_field_for_drift(store, session, request, phase, readings);
  const double total_nT = options.lab_field->field_nT.norm();
  solver::FitResult sensor;
  if (sensor_model == Model::kAttitude) {
    sensor = fit_attitude_for_drift(drift, readings, sensor_options, frame.text());
  } else {
    // Total only: each reading's total is that of the site's field plus the variation.
    std::vector<solver::ReadingPair> totals;
    for (const auto& r : readings)
      totals.push_back(solver::make_scalar_pair(
          r.label, r.set, r.attitude, (options.lab_field->field_nT + r.lab_variation_nT).norm(),
          r.measured_nT));
    sensor = solver::fit(totals, sensor_options);
  }
  add_drift_notes(drift, sensor);
  carrier->composition =
      solver::compose_corrections(sensor, *carrier, pairs, total_nT,
                                  name_of(session_id) + " reference phase, model " +
                                      std::string(solver::to_string(sensor_model)));
}

// --test-session: the other session's readings as this fit's model takes them.
std::vector<solver::ThermalReading> test_session_readings(const db::Store& store,
                                                          const FitRequest& request,
                                                          const solver::FitOptions& options) {
  const int64_t id = *request.test_session;
  const bool thermal = options.thermal.has_value();
  if (!reads_lab_field(options))
    return thermal_pairs(store, id, pairs_of(store, id, request.include_unstable, nullptr).pairs(),
                         thermal);
  const auto steps = store.steps(id);
  const std::string phase = choose_phase(steps, id, request.phase, db::kCarrierPhase);
  const db::SessionRecord session = store.session(id);
  const SensorFrame frame = sensor_frame(store, session, chain_for(request, session));
  return thermal_oriented(store, id, phase, oriented_readings(steps, phase, frame),
                          options.lab_field->field_nT, thermal);
}

}  // namespace

// Two neighbouring links about the same axis would make a two-axis table: not a chain.
std::optional<drivers::KinematicChain> parse_chain(const std::string& text) {
  if (text.empty() || text.back() == ',') return std::nullopt;  // getline drops a last ""
  drivers::KinematicChain chain;
  std::stringstream in(text);
  std::string part;
  std::size_t i = 0;
  while (std::getline(in, part, ',')) {
    const auto link = drivers::parse_chain_link(part);
    if (!link || i >= 3) return std::nullopt;
    if (i > 0 && chain.links[i - 1].axis == link->axis) return std::nullopt;
    chain.links[i++] = *link;
  }
  if (i != 3) return std::nullopt;
  return chain;
}

std::string chain_text(const drivers::KinematicChain& chain) {
  return drivers::to_string(chain.links[0]) + "," + drivers::to_string(chain.links[1]) + "," +
         drivers::to_string(chain.links[2]);
}

FitRequest procedure_request(const procedures::Procedure& procedure) {
  FitRequest request;
  request.options = procedure.fit;
  request.orthogonality_from = procedure.fit_sources.orthogonality_from;
  request.lab_field.from_session = procedure.fit_sources.lab_field_from;
  request.compose = procedure.fit_sources.compose;
  request.acceptance = procedure.acceptance;
  return request;
}

void check_fit_sources(const db::Store& store, const procedures::Procedure& procedure) {
  const FitRequest request = procedure_request(procedure);
  const std::string where = "procedure " + procedure.name + " [fit]: ";
  try {
    if (request.orthogonality_from) {
      solver::FitOptions options;
      use_orthogonality_from(store, *request.orthogonality_from, &options);
    }
    if (request.lab_field.from_session) {
      std::optional<solver::LabFieldEstimate> estimate;
      estimated_lab_field(store, request, &estimate);
    }
  } catch (const db::NotFound& e) {
    throw std::invalid_argument(where + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  } catch (const solver::DataError& e) {
    throw std::invalid_argument(where + e.what());
  }
}

SessionFit fit_session(const db::Store& store, int64_t session_id, const FitRequest& request) {
  const db::SessionRecord session = store.session(session_id);
  // A step stored unstable reaches no fit unless asked for (the pairs filter the same way);
  // the report says which were left out.
  std::string left_out;
  for (const auto& name : store.unstable_steps(session_id))
    left_out += (left_out.empty() ? "" : ", ") + name;
  // The steps themselves only for the models that read them (plane scans, attitude, the
  // sensor's fit of a composition): a paired fit of 10^6 readings needs its pairs alone.
  const bool reads_steps = request.options.model == Model::kOrthogonality ||
                           reads_lab_field(request.options) || request.compose;
  std::vector<db::StepRecord> steps;
  if (reads_steps) steps = store.steps(session_id);
  if (!request.include_unstable)
    std::erase_if(steps, [](const db::StepRecord& s) { return s.unstable; });
  SessionFit out{request.options, {}, {}, {}};
  const auto note_unstable = [&] {
    if (left_out.empty()) return;
    out.result.warnings.push_back(
        (request.include_unstable ? "steps stored unstable, fitted as asked (--include-unstable): "
                                  : "steps stored unstable, left out of the fit: ") +
        left_out);
  };
  solver::FitOptions& options = out.options;
  if (request.compose && options.model != Model::kAffine)
    throw std::invalid_argument(
        "--compose applies to the paired affine fit (--model affine), not "
        "to model " +
        std::string(solver::to_string(options.model)));
  if (options.model == Model::kOrthogonality) {
    out.result = fit_plane_scans(steps, session_id, request.phase);
    note_unstable();
    return out;
  }
  if (request.orthogonality_from)
    use_orthogonality_from(store, *request.orthogonality_from, &options);
  std::optional<solver::LabFieldEstimate> estimate;
  const bool needs_field = reads_lab_field(options) || request.compose;
  SensorFrame frame;
  if (needs_field) {
    frame = sensor_frame(store, session, chain_for(request, session));
    options.lab_field = lab_field_for(store, request, session, &estimate);
  }

  std::vector<solver::Vec3> measured;  // attitude: the fit set's readings, for the coverage
  if (reads_lab_field(options)) {
    const std::string phase = choose_phase(steps, session_id, request.phase, db::kCarrierPhase);
    auto readings = oriented_readings(steps, phase, frame);
    const DriftOutcome drift = vary_lab_field_for_drift(store, session, request, phase, readings);
    for (const auto& r : readings)
      if (r.set == solver::ReadingSet::kFit) measured.push_back(r.measured_nT);
    if (options.thermal) {
      out.result = solver::fit_thermal_model(
          thermal_oriented(store, session_id, phase, readings, options.lab_field->field_nT, true),
          options);
      if (options.model == Model::kAttitude)
        out.result.attitude = solver::AttitudeModel{
            *options.lab_field, solver::frame_alignment(out.result.A), frame.text()};
    } else {
      out.result = fit_attitude_for_drift(drift, readings, options, frame.text());
    }
    add_drift_notes(drift, out.result);
  } else {
    db::PairSource source;
    auto pairs = pairs_of(store, session_id, request.include_unstable, &source);
    const DriftOutcome drift =
        correct_pairs_for_drift(store, session, request,
                                sensor_frame(store, session, drift_chain(request, session)), pairs);
    // Corrected pairs are not the stored ones, nor is a thermal fit's correction M (Fm - b):
    // the fit keeps its readings of its own.
    // Nor are they when the revisits were dropped (the source counts them).
    if (!drift.applied && !options.thermal && source.count == pairs.size()) out.pairs = source;
    out.result = options.thermal
                     ? solver::fit_thermal_model(
                           thermal_pairs(store, session_id, pairs.pairs(), true), options)
                     : solver::fit(pairs, options);
    add_drift_notes(drift, out.result);
    if (!out.result.sphere_coverage)  // of the fit set, without a copy of its fields
      out.result.sphere_coverage = solver::direction_coverage(pairs, out.result.b);
    if (options.orthogonality) out.result.warnings.push_back(kPairedDecompositionNote);
    if (request.compose) {
      compose_sensor(store, session, request, steps, pairs.pairs(), frame, options, &out.result);
    }
    if (out.pairs) out.fitted = std::move(pairs);
  }
  out.result.lab_field_estimate = estimate;
  if (request.test_session) {
    add_test_session(*request.test_session, test_session_readings(store, request, options),
                     out.result);
    out.pairs.reset();  // its readings are not all this session's pairs
    out.fitted = {};
  }
  if (!out.result.sphere_coverage && !measured.empty())
    out.result.sphere_coverage = solver::direction_coverage(measured, out.result.b);
  note_unstable();
  return out;
}

}  // namespace rig::app
