// The scalar (total-field) model across temperature (issue 31): only |F| is known, so with
// dT = T - T0 and g_i = 1 + s1_i dT,
//   |F^| = |M0 diag(1 / g) (Fm - b(T))|,  b(T) = b0 + b1 dT [+ b2 dT^2],
// M0 upper triangular (scalar.h: the convention that fixes the rotation |.| cannot see). With
// A0 = M0^-1 this is thermal.h's F^ = A(T)^-1 (Fm - b(T)), A(T) = diag(g) A0, so ThermalFit
// holds it as it holds the affine form (a = A0) and every consumer of a ThermalFit (correct(),
// the exports' apply(), the report) takes it unchanged. It is also exactly the simulator's
// truth: |F| = |(S0 C)^-1 diag(1 / g) (Fm - o(T))| and (S0 C)^-1 = R M0 (QR). Private to solver/.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rig/solver/thermal.h"

namespace rig::solver::internal {

// Unknowns, in FitResult::parameters' order: M0's upper triangle (M11 M12 M13 M22 M23 M33), b0,
// b1, (b2), s1, each three. Gauss-Newton with step halving from the algebraic ellipsoid of
// every reading (tempcos zero); reference totals |F| = reference_nT.norm().
ThermalFit fit_thermal_total(const std::vector<ThermalReading>& readings, ThermalOrder order,
                             double t0_c);

// s^2 (J^T J)^-1 at `fit` over those unknowns.
Eigen::MatrixXd thermal_total_covariance(const std::vector<ThermalReading>& readings,
                                         const ThermalFit& fit);

}  // namespace rig::solver::internal
