// A fit with a thermal model (issue 31) as a FitResult like any other: the model of thermal.h
// fitted on the fit set's readings over every temperature point, each reading evaluated at its
// own temperature, the cross-validation leave-one-temperature-out. Pure: no I/O.
#pragma once

#include <vector>

#include "rig/solver/fit.h"
#include "rig/solver/thermal.h"

namespace rig::solver {

// T0: the fit set's temperature point nearest the mean of its points (20 C of -20, 20, 60), so
// that b and A at T0 are those of a point that was measured.
double thermal_reference_point(const std::vector<ThermalReading>& readings);

// options.thermal is the order; options.model (affine or attitude: the vector form; scalar: the
// total form, |F| alone) names the fit. Its A and b are the model's at T0 (M = A^-1), its
// parameters A (the scalar model's M, upper triangular), b at T0 then the tempcos (b1_T.. nT/C,
// b1_T2.. nT/C^2 when quadratic, s1_T.. 1/C), each reading's after error |F^(T)| - |F| at the
// reading's temperature. Cross-validation (options.cross_validate, with a point more than the
// order needs) leaves each temperature point out in turn. Throws DataError as fit_thermal();
// std::invalid_argument without options.thermal.
FitResult fit_thermal_model(const std::vector<ThermalReading>& readings, const FitOptions& options);

// The covariance of fit_thermal_model's parameters (in their order) at `fit`, from the readings
// it was fitted on: s^2 (J^T J)^-1 per axis, the axes independent.
Eigen::MatrixXd thermal_covariance(const std::vector<ThermalReading>& readings,
                                   const ThermalFit& fit);

// A reading the fit was not made from (another session's, rig fit --test-session) corrected by
// the fit at the reading's temperature when it has a thermal model, else F^ = M (Fm - b).
ReadingResult evaluate_reading(const FitResult& fit, const ThermalReading& reading);

}  // namespace rig::solver
