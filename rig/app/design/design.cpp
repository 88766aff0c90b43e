#include "rig/app/design/design.h"

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "design_file.h"
#include "rig/app/common/files.h"

namespace rig::app {

namespace {

// "0.5nT" -> 0.5 when the unit is `unit` (or absent); nothing else.
std::optional<double> figure(const std::string& text, const std::string& unit) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
  const std::string rest = text.substr(used);
  if (!rest.empty() && rest != unit) return std::nullopt;
  if (!std::isfinite(value) || value <= 0) return std::nullopt;
  return value;
}

solver::Model design_model(const std::string& text) {
  const std::optional<solver::Model> model = solver::model_from_string(text);
  if (!model || *model == solver::Model::kOrthogonality)
    throw std::invalid_argument("--model: '" + text +
                                "' is not a model rig design designs for (affine, scalar, "
                                "attitude)");
  return *model;
}

}  // namespace

procedures::DesignTarget parse_design_target(const std::string& text) {
  procedures::DesignTarget out;
  const std::string usage =
      ": expected b=<nT>nT and/or A=<ppm>ppm (M for the scalar model), "
      "e.g. b=0.5nT,A=50ppm";
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, end - start);
    const std::size_t equals = part.find('=');
    const std::string key = part.substr(0, equals);
    const bool offset = key == "b", matrix = key == "A" || key == "M";
    if (equals == std::string::npos || (!offset && !matrix))
      throw std::invalid_argument("--target: '" + part + "'" + usage);
    std::optional<double>& slot = offset ? out.offset_nT : out.matrix_ppm;
    if (slot) throw std::invalid_argument("--target: '" + key + "' given twice");
    slot = figure(part.substr(equals + 1), offset ? "nT" : "ppm");
    if (!slot)
      throw std::invalid_argument("--target: '" + part + "': the value must be a number > 0 in " +
                                  (offset ? "nT" : "ppm") + usage);
    start = end + 1;
  }
  return out;
}

DesignedProcedure design_procedure(const DesignChoice& choice, const drivers::RigProfile& profile,
                                   const std::string& software_version) {
  procedures::DesignRequest request;
  request.model = design_model(choice.model);
  if (choice.minutes.has_value() == !choice.target.empty())
    throw std::invalid_argument("--target or --minutes: give exactly one of them");
  if (choice.minutes) {
    if (!(*choice.minutes > 0) || !std::isfinite(*choice.minutes))
      throw std::invalid_argument("--minutes: must be a number > 0");
    request.target.minutes = choice.minutes;
  } else {
    request.target = parse_design_target(choice.target);
  }
  request.test_attitudes = choice.test_attitudes;
  request.name = choice.name.empty() ? "design-" + choice.model : choice.name;

  DesignedProcedure out;
  out.design = procedures::design_procedure(request, profile);
  // The file is what counts: planned again as `rig validate` will read it.
  const std::string body = internal::design_body(out.design.procedure);
  procedures::Procedure procedure = procedures::parse_procedure(body, choice.output.string());
  procedures::PlanOutcome outcome = procedures::check_plan(procedure, profile);
  if (!outcome.plan || !predicted_uncertainty(*outcome.plan))
    throw std::logic_error("rig design: the designed procedure does not plan on rig '" +
                           profile.name + "'");
  out.predicted = *predicted_uncertainty(*outcome.plan);
  out.text =
      internal::design_header(choice, out.design, out.predicted, software_version) + "\n" + body;
  out.validation = {std::move(procedure), std::move(outcome), profile.name};
  return out;
}

void write_design(const DesignedProcedure& designed, const std::filesystem::path& file) {
  write_file_atomically(file, designed.text);
}

nlohmann::json design_json(const DesignedProcedure& designed, const std::filesystem::path& file) {
  nlohmann::json trials = nlohmann::json::array();
  for (const procedures::DesignTrial& t : designed.design.trials)
    trials.push_back({{"fit_attitudes", t.fit_attitudes},
                      {"samples", t.samples},
                      {"total_s", t.total_s},
                      {"worst_offset_nT", t.worst_offset_nT},
                      {"worst_matrix_ppm", t.worst_matrix_ppm}});
  nlohmann::json out = validation_json(designed.validation);
  out["file"] = file.string();
  out["candidates"] = designed.design.candidates;
  out["trials"] = trials;
  out["order_reason"] = designed.design.order_reason;
  return out;
}

}  // namespace rig::app
