// `rig validate`: a procedure checked against a rig profile before anything moves, and its plan.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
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

// Throws procedures::ProcedureError when the file cannot be read as a procedure, with every
// problem at once: the file's own and, where it parsed far enough (phases and attitudes), the
// plan's against the rig (limits, rates, design), checked on what did parse.
Validation validate_procedure(const std::filesystem::path& file, const drivers::RigProfile& profile);

nlohmann::json validation_json(const Validation& validation);
nlohmann::json diagnostics_json(const std::vector<procedures::Diagnostic>& list);

}  // namespace rig::app
