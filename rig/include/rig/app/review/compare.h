// Two fits side by side (issue 14): of one session, or of two sessions of the same sensor. The
// comparison model pairs their parameters by name (each with its standard error, and how many
// combined standard errors apart they are) and their readings by label (each reading's after
// error under either fit); the JSON and the HTML renderers read it and compute nothing.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "rig/app/review/report.h"
#include "rig/db/store.h"
#include "rig/solver/fit.h"

namespace rig::app {

// A fit named by its session, and its id (none: the session's accepted fit, else its latest).
struct FitRef {
  int64_t session = 0;
  std::optional<int64_t> fit;
};
// "12" or "12:3" (session 12, fit 3); std::invalid_argument naming `field` otherwise.
FitRef parse_fit_ref(const std::string& field, const std::string& text);

// The session's accepted fit, else its latest; none when it has no fit.
std::optional<int64_t> preferred_fit(const db::Store& store, int64_t session);

struct ParameterRow {
  std::string name;
  std::optional<solver::Parameter> a, b;  // none: that fit's model has no such parameter
  // Only for two fits of one model: a parameter of another model means something else under
  // the same name (an affine fit's b is the carrier's offset, an attitude fit's the sensor's
  // own and the carrier's together), and its difference in sigmas has no meaning (issue 26).
  std::optional<double> difference;  // b - a
  std::optional<double> sigmas;      // |b - a| / sqrt(se_a^2 + se_b^2), when both have one
};

struct ReadingRow {
  std::string label;
  solver::ReadingSet set = solver::ReadingSet::kFit;  // in fit a, else in fit b
  std::optional<double> a_after_nT, b_after_nT;       // |F^| - |F| under each fit
};

struct FitComparison {
  Report a, b;
  // For fits of two models, what each fit's parameters describe and why they are not compared,
  // for the top of the page; none for fits of one model.
  std::optional<std::string> models_differ;
  std::vector<ParameterRow> parameters;  // a's order, then those only b has
  std::vector<ReadingRow> readings;      // a's order, then those only b has
};

// Throws db::NotFound for an unknown session or fit (or a session with none), and
// std::invalid_argument for fits of two sessions whose sensors are not the same known serial,
// and Cancelled (common/cancel.h) once `stop` is requested.
FitComparison compare_fits(const db::Store& store, const FitRef& a, const FitRef& b,
                           const std::stop_token& stop = {});

// What a fit of `model` corrects, against which reference, for a reviewer.
std::string model_meaning(solver::Model model);

// {"a": report_json, "b": report_json, "models_differ": text or null, "parameters": [...],
//  "readings": [...]}
nlohmann::json comparison_json(const FitComparison& comparison);

// The comparison's sections (<section id="compare-summary">, headed by
// <p id="models-differ"> for fits of two models, "compare-parameters",
// "compare-readings" with the overlaid after errors as an <svg>), every text escaped.
std::string render_comparison_html(const FitComparison& comparison);

}  // namespace rig::app
