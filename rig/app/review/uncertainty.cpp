#include "rig/app/review/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>

#include "rig/drivers/kinematics.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/design.h"
#include "rig/solver/data_error.h"
#include "rig/solver/prediction.h"

namespace rig::app {

namespace {

constexpr double kPpm = 1e6;

bool usable(const db::StepRecord& step) {
  return step.status == db::StepStatus::kCompleted && step.mean_nT && !step.unstable;
}

// The fit's own design: its fit-set attitudes (outliers left out, as the fit left them) and its
// test attitudes, each with the field the sensor saw there and its step's samples.
struct SessionDesign {
  std::vector<solver::DesignPoint> points;
  std::string field_basis;
};

SessionDesign session_design(const std::vector<db::StepRecord>& steps, const db::FitRecord& fit,
                             const drivers::RigProfile& profile) {
  const solver::FitResult& r = fit.result;
  const bool attitude = r.model == solver::Model::kAttitude;
  std::map<std::string, const db::StepRecord*> reference, carrier;
  for (const db::StepRecord& step : steps) {
    if (!usable(step)) continue;
    if (step.phase == db::kReferencePhase) reference[step.label] = &step;
    if (step.phase == db::kCarrierPhase) carrier[step.label] = &step;
  }
  SessionDesign design;
  // The attitude model fits one phase against R^T B: the carrier's by default (fit_session).
  const auto& fitted = attitude && carrier.empty() ? reference : carrier;
  for (const auto& [label, step] : fitted) {
    if (std::find(r.outliers.begin(), r.outliers.end(), label) != r.outliers.end()) continue;
    solver::Vec3 field;
    if (attitude) {
      const solver::Attitude a = step->measured.value_or(step->commanded);
      field = drivers::attitude_rotation(profile.kinematics, {a.phi_deg, a.gamma_deg, a.theta_deg})
                  .transpose() *
              fit.options.lab_field->field_nT;
    } else {
      const auto ref = reference.find(label);
      if (ref == reference.end()) continue;  // no pair: the fit did not have it either
      field = *ref->second->mean_nT;
    }
    design.points.push_back({field, step->set, std::max(step->sample_count, 1)});
  }
  design.field_basis =
      attitude ? "R^T B at the stored angles through the profile's chain, B the fit's lab field"
               : "the stored reference readings as the fields the fit saw";
  return design;
}

std::string missing_profile_part(const db::SessionRecord& session, const db::FitRecord& fit,
                                 std::optional<drivers::RigProfile>& profile) {
  if (fit.result.model == solver::Model::kOrthogonality)
    return "no prediction for the orthogonality model (a plane scan's uncertainty is its "
           "sinusoids')";
  if (fit.result.parameters.empty()) return "the fit has no parameter standard errors";
  if (!session.rig_profile)
    return "the session has no rig profile stored (an import): no noise model";
  try {
    profile = drivers::parse_profile(*session.rig_profile, "stored profile");
  } catch (const std::exception& e) {
    return std::string("the stored rig profile does not parse: ") + e.what();
  }
  if (!profile->magnetometer.noise_nT)
    return "the session's rig profile has no [magnetometer] noise_nT: no noise model to predict "
           "from";
  if (fit.result.model == solver::Model::kAttitude && !fit.options.lab_field)
    return "the attitude fit has no lab field stored";
  return "";
}

std::string basis_text(const SessionDesign& design, bool noisy_reference) {
  int fit_points = 0, least = 0, most = 0;
  for (const solver::DesignPoint& p : design.points) {
    if (p.set != solver::ReadingSet::kFit) continue;
    least = fit_points == 0 ? p.samples : std::min(least, p.samples);
    most = std::max(most, p.samples);
    ++fit_points;
  }
  const std::string samples =
      least == most ? std::to_string(least) : std::to_string(least) + ".." + std::to_string(most);
  return std::to_string(fit_points) + " fit attitudes of the session, " + samples +
         " samples a step, the stored profile's noise model" +
         (noisy_reference ? " (the reference phase's noise included)" : "") + ", " +
         design.field_basis;
}

}  // namespace

UncertaintyCheck check_uncertainty(const db::Store& store, const db::SessionRecord& session,
                                   const db::FitRecord& fit) {
  UncertaintyCheck out;
  std::optional<drivers::RigProfile> profile;
  out.missing = missing_profile_part(session, fit, profile);
  if (!out.missing.empty()) return out;
  const solver::Model model = fit.result.model;
  const SessionDesign design = session_design(store.steps(session.id), fit, *profile);
  const solver::DesignNoise noise = procedures::prediction_noise(model, *profile);
  solver::Prediction prediction;
  try {
    prediction = solver::predict_uncertainty(model, design.points, noise);
  } catch (const solver::DataError& e) {
    out.missing = std::string("the session's stored steps give no prediction: ") + e.what();
    return out;
  }
  out.basis = basis_text(design, noise.noisy_reference);
  for (const auto& c : solver::compare_std_errors(prediction, model, fit.result.parameters)) {
    const bool field = !c.name.empty() && c.name.front() == 'b';
    const double scale = field ? 1.0 : kPpm;
    out.parameters.push_back(
        {c.name, field ? "nT" : "ppm", c.predicted * scale, c.achieved * scale, c.ratio()});
    out.worst_ratio = std::max(out.worst_ratio, c.ratio());
  }
  out.unexplained = out.worst_ratio > solver::kUnexplainedErrorRatio;
  out.predicted_test_after_rms_nT = prediction.test_after_rms_nT;
  if (prediction.test_after_rms_nT && fit.result.test_set)
    out.achieved_test_after_rms_nT = fit.result.test_set->after.rms;
  return out;
}

std::vector<std::vector<std::string>> uncertainty_rows(const UncertaintyCheck& check) {
  const auto g = [](double v, const char* format) {
    char text[48];
    std::snprintf(text, sizeof text, format, v);
    return std::string(text);
  };
  std::vector<std::vector<std::string>> rows;
  for (const UncertaintyRow& r : check.parameters)
    rows.push_back(
        {r.name, g(r.predicted, "%.3g"), g(r.achieved, "%.3g"), g(r.ratio, "%.2fx"), r.unit});
  return rows;
}

std::string unexplained_error_text(const UncertaintyCheck& check) {
  if (!check.unexplained) return "";
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.1f", check.worst_ratio);
  return std::string("achieved standard errors up to ") + ratio +
         "x the predicted: " + std::string(kUnexplainedErrorText);
}

std::string test_after_rms_text(const UncertaintyCheck& check) {
  if (!check.predicted_test_after_rms_nT || !check.achieved_test_after_rms_nT) return "";
  char text[96];
  std::snprintf(text, sizeof text, "Test after-RMS: predicted %.3g nT, achieved %.3g nT",
                *check.predicted_test_after_rms_nT, *check.achieved_test_after_rms_nT);
  return text;
}

nlohmann::json uncertainty_json(const UncertaintyCheck& check) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json rows = nlohmann::json::array();
  for (const UncertaintyRow& r : check.parameters)
    rows.push_back({{"name", r.name},
                    {"unit", r.unit},
                    {"predicted", r.predicted},
                    {"achieved", r.achieved},
                    {"ratio", r.ratio}});
  return {
      {"missing", check.missing.empty() ? nlohmann::json(nullptr) : nlohmann::json(check.missing)},
      {"basis", check.basis},
      {"parameters", std::move(rows)},
      {"worst_ratio", check.worst_ratio},
      {"unexplained", check.unexplained},
      {"flag", check.unexplained ? nlohmann::json(kUnexplainedErrorText) : nullptr},
      {"predicted_test_after_rms_nT", optional(check.predicted_test_after_rms_nT)},
      {"achieved_test_after_rms_nT", optional(check.achieved_test_after_rms_nT)}};
}

}  // namespace rig::app
