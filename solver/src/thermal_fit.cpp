#include "rig/solver/thermal_fit.h"

#include <chrono>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rig::solver {
namespace {

// The vector form's A at T0, or the total form's M0 = A0^-1 (upper triangular, as the scalar
// model's M), then b0, the tempcos: thermal_covariance's order, whose diagonal gives M0's errors.
void add_parameters(const ThermalFit& t, const Eigen::MatrixXd& covariance,
                    std::vector<Parameter>& out) {
  if (t.form == ThermalForm::kTotal) {
    const Mat3 m0 = t.a.inverse();
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c)
        out.push_back({"M" + std::to_string(r + 1) + std::to_string(c + 1), m0(r, c),
                       std::sqrt(covariance(static_cast<Eigen::Index>(out.size()),
                                            static_cast<Eigen::Index>(out.size())))});
  } else {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out.push_back(
            {"A" + std::to_string(r + 1) + std::to_string(c + 1), t.a(r, c), t.a_se(r, c)});
  }
  for (int i = 0; i < 3; ++i) out.push_back({"b" + std::to_string(i + 1), t.b0(i), t.b0_se(i)});
  for (int i = 0; i < 3; ++i)
    out.push_back({"b" + std::to_string(i + 1) + "_T", t.b1(i), t.b1_se(i)});
  if (t.order == ThermalOrder::kQuadratic)
    for (int i = 0; i < 3; ++i)
      out.push_back({"b" + std::to_string(i + 1) + "_T2", t.b2(i), t.b2_se(i)});
  for (int i = 0; i < 3; ++i)
    out.push_back({"s" + std::to_string(i + 1) + "_T", t.s1(i), t.s1_se(i)});
}

// The held-out figures in words: what the verdict says about temperatures the model has not
// seen.
std::string holdout_text(const ThermalCrossValidation& cv) {
  std::ostringstream out;
  out.precision(3);
  out << "each temperature point left out and predicted from the others (" << to_string(cv.order)
      << "): " << cv.rms_nT << " nT RMS (";
  for (std::size_t i = 0; i < cv.points.size(); ++i)
    out << (i ? ", " : "") << cv.points[i].point_c << " C: " << cv.points[i].after_rms_nT << " nT";
  out << ")";
  return out.str();
}

}  // namespace

double thermal_reference_point(const std::vector<ThermalReading>& readings) {
  std::set<double> points;
  for (const auto& r : readings)
    if (r.set == ReadingSet::kFit) points.insert(r.point_c);
  if (points.empty()) throw DataError("a thermal model needs readings in the fit set");
  const double mean =
      std::accumulate(points.begin(), points.end(), 0.0) / static_cast<double>(points.size());
  double best = *points.begin();
  for (double p : points)
    if (std::abs(p - mean) < std::abs(best - mean)) best = p;
  return best;
}

ReadingResult evaluate_reading(const FitResult& fit, const ThermalReading& r) {
  const Vec3 corrected = fit.thermal ? fit.thermal->fit.correct(r.measured_nT, r.temperature_c)
                                     : Vec3(fit.M * (r.measured_nT - fit.b));
  ReadingResult out;
  out.label = r.label;
  out.set = r.set;
  out.before_nT = r.measured_nT.norm() - r.reference_nT.norm();
  out.after_nT = corrected.norm() - r.reference_nT.norm();
  out.vector_residual_nT = corrected - r.reference_nT;
  return out;
}

FitResult fit_thermal_model(const std::vector<ThermalReading>& readings,
                            const FitOptions& options) {
  if (!options.thermal) throw std::invalid_argument("fit_thermal_model needs options.thermal");
  const auto started = std::chrono::steady_clock::now();
  std::vector<ThermalReading> fit_set;
  for (const auto& r : readings)
    if (r.set == ReadingSet::kFit) fit_set.push_back(r);
  const double t0 = thermal_reference_point(readings);
  const ThermalForm form =
      options.model == Model::kScalar ? ThermalForm::kTotal : ThermalForm::kVector;
  FitResult result;
  result.model = options.model;
  ThermalResult thermal;
  thermal.fit = fit_thermal(fit_set, *options.thermal, t0, form);
  for (const auto& r : fit_set) thermal.points_c.push_back(r.point_c);
  std::sort(thermal.points_c.begin(), thermal.points_c.end());
  thermal.points_c.erase(std::unique(thermal.points_c.begin(), thermal.points_c.end()),
                         thermal.points_c.end());
  thermal.min_c = thermal.max_c = fit_set.front().temperature_c;
  for (const auto& r : fit_set) {
    thermal.min_c = std::min(thermal.min_c, r.temperature_c);
    thermal.max_c = std::max(thermal.max_c, r.temperature_c);
  }
  thermal.choice = choose_thermal_order(fit_set, t0, form);
  const ThermalFit& t = thermal.fit;
  result.A = t.a;
  result.M = t.a.inverse();
  result.b = t.b0;
  result.covariance = thermal_covariance(fit_set, t);
  add_parameters(t, *result.covariance, result.parameters);
  result.condition_number = t.condition_number;
  if (result.condition_number > options.condition_warning) {
    std::ostringstream w;
    w << "condition number " << result.condition_number << " exceeds " << options.condition_warning
      << ": the attitudes and temperatures barely determine the thermal model";
    result.warnings.push_back(w.str());
  }
  result.thermal = thermal;

  // The readings at their own temperatures, and the per-set summaries.
  std::vector<double> before[2], after[2];
  for (const auto& r : readings) {
    result.readings.push_back(evaluate_reading(result, r));
    const int k = r.set == ReadingSet::kFit ? 0 : 1;
    before[k].push_back(result.readings.back().before_nT);
    after[k].push_back(result.readings.back().after_nT);
  }
  result.fit_set = {summarize(before[0]), summarize(after[0])};
  if (!before[1].empty()) result.test_set = SetSummary{summarize(before[1]), summarize(after[1])};

  // Leave-one-temperature-out: the order asked for (the choice may have made it already).
  const auto& choice = result.thermal->choice;
  const bool can_cv = thermal.points_c.size() >= static_cast<std::size_t>(*options.thermal) + 2;
  if (options.cross_validate && can_cv) {
    const ThermalCrossValidation cv =
        *options.thermal == ThermalOrder::kLinear && choice.linear ? *choice.linear
        : *options.thermal == ThermalOrder::kQuadratic && choice.quadratic
            ? *choice.quadratic
            : cross_validate_thermal(fit_set, *options.thermal, t0, form);
    std::size_t m = 0;
    for (auto& r : result.readings)
      if (r.set == ReadingSet::kFit) r.cv_after_nT = cv.after_nT[m++];
    result.cross_validation = SetSummary{summarize(before[0]), summarize(cv.after_nT)};
    result.cross_validation_method = "leave-one-temperature-out";
    result.warnings.push_back("across temperature: " + holdout_text(cv));
  } else if (options.cross_validate) {
    result.warnings.push_back("across temperature: not cross-validated: a " +
                              std::string(to_string(*options.thermal)) + " model needs " +
                              std::to_string(static_cast<int>(*options.thermal) + 2) +
                              " temperature points to leave one out, and these have " +
                              std::to_string(thermal.points_c.size()));
  }
  result.warnings.push_back("thermal order: " + choice.reason);
  if (choice.order != *options.thermal)
    result.warnings.push_back("thermal order: fitted " + std::string(to_string(*options.thermal)) +
                              " as asked, but leave-one-temperature-out prefers " +
                              std::string(to_string(choice.order)) + ": refit with --thermal " +
                              std::string(to_string(choice.order)));

  result.summary.algorithm = form == ThermalForm::kTotal
                                 ? "Gauss-Newton with step halving (scalar thermal, QR)"
                                 : "Gauss-Newton per axis (thermal, QR)";
  result.summary.termination = "converged";
  result.summary.iterations = t.iterations;
  result.summary.end_state = "converged (Gauss-Newton step below 1e-13 of the parameters)";
  result.summary.converged = true;
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace rig::solver
