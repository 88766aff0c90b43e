// The affine model across temperature (issue 31): each sensor axis i, at temperature T with
// dT = T - T0,
//   Fm_i = (1 + s1_i dT) (A_i . F) + b0_i + b1_i dT [+ b2_i dT^2]
// A_i the i-th row of the model's A at T0, b(T) a polynomial of order 1 (linear) or 2
// (quadratic), the scale's tempco s1 linear. This is the simulator's truth (magnetic_truth.h:
// S(T) = S0 (1 + s1 dT), o(T) = o0 + o1 dT + o2 dT^2) for a carrier-free sensor, where A = S0 C
// and b = o. Fitted over every temperature point together, per axis by Gauss-Newton from the
// linear least squares with s1 = 0 (the product s1 A_i is the only non-linear term, and small).
// Correction at T: F^ = A(T)^-1 (Fm - b(T)), A(T) = diag(1 + s1 dT) A. Pure: no I/O.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/reading.h"

namespace rig::solver {

enum class ThermalOrder { kLinear = 1, kQuadratic = 2 };

// What the reference gives: the vector F (the affine and attitude models, above) or its total
// |F| alone (the scalar model: |A(T)^-1 (Fm - b(T))| = |F| with A0 = M0^-1, M0 upper
// triangular; solver/src/thermal_total.h). The correction F^ is the same function of a, b, s1.
enum class ThermalForm { kVector, kTotal };

struct ThermalReading {
  Vec3 reference_nT = Vec3::Zero();  // F
  Vec3 measured_nT = Vec3::Zero();   // Fm
  double temperature_c = 0.0;        // the sensor's, as stored with the step
  double point_c = 0.0;              // the temperature point it was taken at (for grouping)
  std::string label{};               // the step's, for the per-reading results
  ReadingSet set = ReadingSet::kFit;
};

struct ThermalFit {
  ThermalOrder order = ThermalOrder::kLinear;
  ThermalForm form = ThermalForm::kVector;
  double t0_c = 0.0;
  Mat3 a = Mat3::Identity();                                     // at T0
  Vec3 b0 = Vec3::Zero(), b1 = Vec3::Zero(), b2 = Vec3::Zero();  // nT, nT/C, nT/C^2
  Vec3 s1 = Vec3::Zero();                                        // 1/C
  // Standard errors (the residual's variance per axis times (J^T J)^-1).
  Vec3 b1_se = Vec3::Zero(), b2_se = Vec3::Zero(), s1_se = Vec3::Zero();
  Mat3 a_se = Mat3::Zero();  // zero in the total form, whose unknowns are M0's, not A's
  Vec3 b0_se = Vec3::Zero();
  double rms_nT = 0.0;  // of the axis residuals
  int iterations = 0;
  // Of each axis' Jacobian at the solution with unit-norm columns, sigma_max / sigma_min: the
  // worst of the three.
  double condition_number = 0.0;

  Mat3 a_at(double temperature_c) const;
  Vec3 b_at(double temperature_c) const;
  Vec3 correct(const Vec3& measured_nT, double temperature_c) const;  // F^
};

// T0: the caller's (a point, or the mean temperature); every reading used. Throws DataError
// with fewer distinct points than the order needs (order + 1) or too few readings.
ThermalFit fit_thermal(const std::vector<ThermalReading>& readings, ThermalOrder order, double t0_c,
                       ThermalForm form = ThermalForm::kVector);

// Leave-one-temperature-out: each point in turn fitted from the others and predicted.
struct ThermalHoldout {
  double point_c = 0.0;
  double after_rms_nT = 0.0;  // total-field error |F^| - |F| at the held-out point
};
struct ThermalCrossValidation {
  ThermalOrder order = ThermalOrder::kLinear;
  std::vector<ThermalHoldout> points;
  double rms_nT = 0.0;  // over every held-out reading
  // Each reading's total-field error when its point was left out, in the readings' order.
  std::vector<double> after_nT;
};
ThermalCrossValidation cross_validate_thermal(const std::vector<ThermalReading>& readings,
                                              ThermalOrder order, double t0_c,
                                              ThermalForm form = ThermalForm::kVector);

// Linear against quadratic by their leave-one-temperature-out RMS (quadratic needs four
// points: three left when one is out). Quadratic is preferred when it predicts the unseen
// points at least 10 % better; `reason` says so with the figures, or why linear is kept.
struct ThermalChoice {
  ThermalOrder order = ThermalOrder::kLinear;
  std::optional<ThermalCrossValidation> linear, quadratic;
  std::string reason;
};
ThermalChoice choose_thermal_order(const std::vector<ThermalReading>& readings, double t0_c,
                                   ThermalForm form = ThermalForm::kVector);

std::string_view to_string(ThermalOrder order);  // "linear", "quadratic"
std::optional<ThermalOrder> thermal_order_from_string(std::string_view text);

// What a fit with a thermal model (FitOptions::thermal) keeps beside the FitResult's A, b (its
// values at T0): the model, the temperature points it was fitted over (the range the
// calibration holds in) and which order leave-one-temperature-out prefers, and why.
struct ThermalResult {
  ThermalFit fit;
  std::vector<double> points_c;     // the fit set's temperature points, ascending
  double min_c = 0.0, max_c = 0.0;  // the fit set's lowest and highest sensor temperature
  ThermalChoice choice;
};

}  // namespace rig::solver
