// `rig design` (issue 27): the procedure that reaches a target uncertainty in the least rig time,
// or the least uncertainty within some minutes, written as a normal procedure file whose
// comments give the prediction and how it was designed. The selection is procedures' design.h;
// this parses the user's terms and writes the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "rig/app/run/validate.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/design.h"

namespace rig::app {

struct DesignChoice {
  std::string model = "affine";  // affine, scalar or attitude
  std::string target;            // "b=0.5nT,A=50ppm" (A or M, either or both), or empty
  std::optional<double> minutes;
  int test_attitudes = 2;
  std::string name;              // the procedure's name; empty: "design-<model>"
  std::filesystem::path output;  // where it will be written (its messages name it)
};

// "b=0.5nT,A=50ppm" -> its figures. Throws std::invalid_argument naming --target and the part.
procedures::DesignTarget parse_design_target(const std::string& text);

struct DesignedProcedure {
  std::string text;       // the file to write
  Validation validation;  // `rig validate` of that text on the same profile
  PredictedUncertainty predicted;
  procedures::Design design;
};

// Throws std::invalid_argument for the user's mistakes (unknown model, malformed target, both or
// neither of target and minutes, a target no design reaches within the limits); nothing written.
DesignedProcedure design_procedure(const DesignChoice& choice, const drivers::RigProfile& profile,
                                   const std::string& software_version);

// The designed text to choice.output, atomically (files.h).
void write_design(const DesignedProcedure& designed, const std::filesystem::path& file);

// `rig validate --json` of the designed file, with the file, the candidates and the trials.
nlohmann::json design_json(const DesignedProcedure& designed, const std::filesystem::path& file);

}  // namespace rig::app
