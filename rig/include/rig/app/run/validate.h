// `rig validate`: a procedure checked against a rig profile before anything moves, and its plan.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/drivers/profile.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/procedure.h"

namespace rig::app {

struct Validation {
  procedures::Procedure procedure;
  procedures::PlanOutcome outcome;  // errors, warnings and, when it can be made, the plan
  std::string profile_name;
};

// A design's predicted uncertainty in the lab's units (issue 27): b in nT, the entries of A or
// M in ppm, the attitude model's installation angles in arcseconds. The figures of merit are
// the worst standard error of each unit times the square root of the plan's rig minutes: a
// design twice as fast at the same uncertainty scores 1/sqrt(2) of the other.
struct PredictedFigure {
  std::string name;  // "b1", "A12", "M33", "angle about x"
  double std_error = 0;
  std::string unit;  // "nT", "ppm", "arcsec"
};
struct PredictedUncertainty {
  std::vector<PredictedFigure> figures;
  std::optional<double> test_after_rms_nT;
  double rig_minutes = 0;
  double worst_offset_nT = 0;   // the largest b standard error
  double worst_matrix_ppm = 0;  // the largest A or M entry's
  double offset_merit = 0;      // worst_offset_nT * sqrt(rig_minutes), nT sqrt(min)
  double matrix_merit = 0;      // ppm sqrt(min)
  std::string basis;            // what the prediction assumed (DesignCheck::prediction_basis)
};
// None when the plan has no prediction (no noise model in the profile, a plane scan).
std::optional<PredictedUncertainty> predicted_uncertainty(const procedures::Plan& plan);

// Throws procedures::ProcedureError when the file cannot be read as a procedure, with every
// problem at once: the file's own and, where it parsed far enough (phases and attitudes), the
// plan's against the rig (limits, rates, design), checked on what did parse.
Validation validate_procedure(const std::filesystem::path& file, const drivers::RigProfile& profile);

nlohmann::json validation_json(const Validation& validation);
nlohmann::json diagnostics_json(const std::vector<procedures::Diagnostic>& list);

}  // namespace rig::app
