// The report's view of a fit across temperature (issue 31): each coefficient against
// temperature with its uncertainty, computed here once for every renderer (text table, HTML
// plots). Nothing here for a fit at one temperature.
#pragma once

#include <optional>
#include <vector>

#include "rig/solver/fit.h"

namespace rig::app {

struct ThermalRow {
  double temperature_c = 0.0;
  bool fitted_point = false;             // one of the temperature points fitted (else between them)
  solver::Vec3 offset_nT;                // b(T) - b(T0): how far the offsets moved from T0
  solver::Vec3 offset_u_nT;              // its expanded uncertainty, k = 2, from the covariance
  solver::Vec3 scale_ppm;                // 1e6 s1 dT: the scale's change from T0
  solver::Vec3 scale_u_ppm;              // k = 2
  std::optional<double> holdout_rms_nT;  // at a fitted point: predicted with it left out
};

// The fitted points and every 10 C between the range's ends (its ends included); empty for a
// fit without a thermal model.
std::vector<ThermalRow> thermal_rows(const solver::FitResult& result);

}  // namespace rig::app
