#include "rig/app/review/thermal_report.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace rig::app {
namespace {

constexpr double kCoverage = 2.0;  // k of every expanded uncertainty, as the certificate's
constexpr double kStepC = 10.0;

// The index of a parameter by name in the covariance's order; nullopt when absent.
std::optional<Eigen::Index> index_of(const solver::FitResult& r, const std::string& name) {
  for (std::size_t k = 0; k < r.parameters.size(); ++k)
    if (r.parameters[k].name == name) return static_cast<Eigen::Index>(k);
  return std::nullopt;
}

// u of g . theta over the parameters named, from the covariance (the standard errors alone
// when the fit has none).
double combined_u(const solver::FitResult& r, const std::vector<std::string>& names,
                  const std::vector<double>& g) {
  double var = 0.0;
  for (std::size_t a = 0; a < names.size(); ++a) {
    const auto ia = index_of(r, names[a]);
    if (!ia) continue;
    for (std::size_t b = 0; b < names.size(); ++b) {
      const auto ib = index_of(r, names[b]);
      if (!ib) continue;
      const double c = r.covariance ? (*r.covariance)(*ia, *ib)
                       : a == b     ? std::pow(r.parameters[a].std_error, 2)
                                    : 0.0;
      var += g[a] * g[b] * c;
    }
  }
  return kCoverage * std::sqrt(std::max(0.0, var));
}

}  // namespace

std::vector<ThermalRow> thermal_rows(const solver::FitResult& r) {
  std::vector<ThermalRow> rows;
  if (!r.thermal) return rows;
  const solver::ThermalFit& f = r.thermal->fit;
  std::set<double> temperatures(r.thermal->points_c.begin(), r.thermal->points_c.end());
  const double low = std::min(r.thermal->min_c, *temperatures.begin());
  const double high = std::max(r.thermal->max_c, *temperatures.rbegin());
  for (double t = std::ceil(low / kStepC) * kStepC; t < high; t += kStepC) temperatures.insert(t);
  temperatures.insert(low);
  temperatures.insert(high);
  const auto& cv = f.order == solver::ThermalOrder::kQuadratic ? r.thermal->choice.quadratic
                                                               : r.thermal->choice.linear;
  for (double t : temperatures) {
    ThermalRow row;
    row.temperature_c = t;
    const auto& points = r.thermal->points_c;
    row.fitted_point = std::find(points.begin(), points.end(), t) != points.end();
    const double dt = t - f.t0_c;
    row.offset_nT = f.b_at(t) - f.b0;
    row.scale_ppm = 1e6 * dt * f.s1;
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      row.offset_u_nT(i) = combined_u(r, {"b" + n + "_T", "b" + n + "_T2"}, {dt, dt * dt});
      row.scale_u_ppm(i) = 1e6 * combined_u(r, {"s" + n + "_T"}, {dt});
    }
    if (row.fitted_point && cv)
      for (const auto& h : cv->points)
        if (h.point_c == t) row.holdout_rms_nT = h.after_rms_nT;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace rig::app
