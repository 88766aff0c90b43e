// `rig fit --thermal linear|quadratic` and `--test-session` (issue 31): a session's readings
// with the sensor's temperature of each step, for the thermal model (solver/thermal_fit.h) or
// for evaluating a fit on another session at its temperatures. Private to rig/app.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rig/db/store.h"
#include "rig/solver/fit.h"
#include "rig/solver/thermal.h"

namespace rig::app {

// Paired readings: F the reference step's mean, Fm the carrier step's, T the carrier step's
// mean sample temperature (the sensor's while Fm was taken); the point from the label
// (procedures::label_point, "a@-20C"), else T to the nearest degree. Throws
// std::invalid_argument when `need_temperature` and a reading has none.
std::vector<solver::ThermalReading> thermal_pairs(const db::Store& store, int64_t session_id,
                                                  const std::vector<solver::ReadingPair>& pairs,
                                                  bool need_temperature);

// One phase's readings against the lab field: F = R^T (B_lab + the reading's lab_variation_nT,
// the drift the reference logged) as the attitude model, T the step's mean sample temperature.
std::vector<solver::ThermalReading> thermal_oriented(
    const db::Store& store, int64_t session_id, const std::string& phase,
    const std::vector<solver::OrientedReading>& readings, const solver::Vec3& lab_field_nT,
    bool need_temperature);

// The fit's test set becomes `other`'s readings (session `other_id`, each labelled
// "session N <label>") evaluated at their temperatures, with its own test steps kept.
void add_test_session(int64_t other_id, std::vector<solver::ThermalReading> other,
                      solver::FitResult& result);

}  // namespace rig::app
