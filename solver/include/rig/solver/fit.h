// Fitting the compensation models, after ceres' Solver::Options / Solver::Summary.
//
//   affine: the paper's 12-parameter model (eq. 15) Fm = A F + b, solved by closed-form linear
//           least squares (QR) and refined with NLopt (LD_LBFGS, analytic gradient) so that the
//           robust losses share the one path.
//   scalar: attitude-independent: M upper triangular and b with |M (Fm - b)| = |F|, from an
//           algebraic ellipsoid least-squares start refined with NLopt.
//   attitude: the affine model against the lab field: the reference at each attitude is
//           R^T B_lab (fit_attitude(); R from the kinematic chain, drivers' kinematics.h); same
//           path as affine, plus the lab field and the angle between the sensor's and the
//           table's frames.
//   orthogonality: the sensor's non-orthogonality C from plane scans (orthogonality.h); not a
//           correction, but stored and reported as a fit of its session
//           (orthogonality_fit_result()).
//
// Either way the correction applied to a later reading is F^ = M (Fm - b) (M = A^-1 for affine).
#pragma once

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rig/solver/data_error.h"
#include "rig/solver/drift_record.h"
#include "rig/solver/orthogonality.h"
#include "rig/solver/reading.h"
#include "rig/solver/reading_columns.h"
#include "rig/solver/statistics.h"
#include "rig/solver/thermal.h"

namespace rig::solver {

enum class Model { kAffine, kScalar, kAttitude, kOrthogonality };
enum class Loss { kL2, kHuber, kCauchy };

std::string_view to_string(Model model);
std::string_view to_string(Loss loss);
std::optional<Model> model_from_string(std::string_view text);
std::optional<Loss> loss_from_string(std::string_view text);

// The lab's field in the table frame (kinematics.h: R^T B is what an ideal sensor sees), nT.
struct LabField {
  Vec3 field_nT = Vec3::Zero();
  Vec3 std_error_nT = Vec3::Zero();  // 1 sigma per table axis; 0 when stated exactly
  std::string source;                // e.g. "profile rig-sim [site]", "session 4 reference"
};

// FitOptions::loss_scale_nT that asks for the scale to be estimated from the data.
inline constexpr double kAutoLossScale = 0.0;

struct FitOptions {
  Model model = Model::kAffine;
  Loss loss = Loss::kL2;
  // Scale a of the robust loss in nT: readings whose residual |r| is below it count
  // quadratically (loss.h). Unused for l2.
  //   kAutoLossScale (0, the default): estimated from the data, so that huber and cauchy work
  //     without tuning. a = k sigma, with sigma the robust per-axis scale of the residuals
  //     (1.4826 MAD for a scalar residual; median |r| / sqrt(2.366) for the affine path's
  //     3-vector, as for outliers below) and k the loss's tuning constant for 95 % efficiency at
  //     Gaussian residuals (huber 1.345, cauchy 2.385 for scalar; 1.628 and 2.666 for a
  //     3-vector residual). sigma is taken at the least-squares (affine) or algebraic (scalar)
  //     start and re-estimated after each reweighting until it settles (affine: each IRLS step;
  //     scalar: each refinement pass), as robust regression packages do (statsmodels RLM, R's
  //     MASS::rlm with MAD rescaling); it is floored at 1e-6 of the mean |F| so that a perfect
  //     fit does not give a = 0. FitResult::loss_scale_nT is the a used.
  //   > 0: that fixed a, in nT.
  double loss_scale_nT = kAutoLossScale;
  // A reading is an outlier when its residual exceeds this many robust scales (1.4826 MAD).
  // Exactly: affine, |A F + b - Fm| > threshold * sigma with the per-axis sigma
  // = median_i |A F_i + b - Fm_i| / sqrt(2.366) (2.366 the median of chi-square with 3 degrees
  // of freedom; for Gaussian residuals this is the sigma 1.4826 MAD estimates on one axis);
  // scalar, |e| > threshold * 1.4826 median_i |e_i|, e = |F^| - |F|. Fit readings only.
  double outlier_threshold = 4.0;
  // Non-orthogonality matrix C of the sensor (paper eq. 4); identity when unknown.
  std::optional<Mat3> orthogonality;
  std::string orthogonality_source;  // where C came from: "session 3 fit 7", a file name
  // Model attitude: the lab field the references are made from (required for it).
  std::optional<LabField> lab_field;
  // Cross-validation: leave-one-out up to this many fit readings, k-fold above.
  bool cross_validate = true;
  int leave_one_out_max = 2000;
  int k_folds = 10;
  // Warn when the design's condition number exceeds this.
  double condition_warning = 1e3;
  // Objective evaluations each NLopt refinement run may use (NLopt's maxeval). The scalar
  // model with the automatic loss scale makes one run per pass of the scale.
  int max_iterations = 500;
  // --thermal (issue 31): b and the scale as polynomials in T - T0 over every temperature point
  // (thermal.h); affine and attitude models. Unset: one temperature, as before.
  std::optional<ThermalOrder> thermal{};

  bool auto_loss_scale() const { return loss_scale_nT == kAutoLossScale; }
  // ceres-style: false with a reason when the options are unusable.
  bool is_valid(std::string* error) const;
};

// How the fit ended. end_state is what to show a person as the solver's state; termination is
// NLopt's raw record of it.
struct SolverSummary {
  std::string algorithm;  // e.g. "QR + NLopt LD_LBFGS"
  // NLopt's name of the result of each refinement run, in order, joined by " -> ": one name
  // ("FTOL_REACHED"), or two when a stalled LBFGS was retried ("ROUNDOFF_LIMITED ->
  // XTOL_REACHED"). For the record: a raw code such as FAILURE here does not mean the fit is
  // unusable; end_state says what it means.
  std::string termination;
  int iterations = 0;  // objective evaluations of the refinement, retries included
  // sum_i rho(s_i), nT^2, with the loss and scale of the refinement: at the closed-form
  // (affine) or algebraic (scalar) start, before any IRLS steps; and at the solution.
  double initial_cost = 0;
  double final_cost = 0;
  double seconds = 0;  // steady-clock time of the whole fit(), cross-validation included
  // (Fields below were added after the ones above: kept last, and with default member
  // initialisers, so that positional initialisation of the older fields still compiles without
  // -Wmissing-field-initializers.)
  // In words, e.g. "converged (relative tolerance of the cost reached)", or "stopped at the
  // best point found: NLopt ended with a round-off limit; the fit is the best of 37
  // evaluations". A refinement that stalls (NLopt FAILURE or ROUNDOFF_LIMITED) is retried once
  // with another local method from its best point before it is reported as stopped; the fit is
  // always the best point found, never worse than the start. Never a bare NLopt code.
  std::string end_state{};
  bool converged = false;  // a convergence tolerance was met (or the fit is a closed form)
};

struct Parameter {
  std::string name;  // "A11".."A33", "b1".."b3" (affine); "M11".., "b1".. (scalar)
  double value = 0;
  double std_error = 0;  // from the Jacobian at the solution, scaled by the residual variance
};

// The paper's decomposition (eq. 15): A = K C, b = (K + I) Fc.
struct Decomposition {
  Mat3 C = Mat3::Identity();
  Mat3 K = Mat3::Identity();
  Vec3 Fc = Vec3::Zero();
  bool orthogonality_given = false;
};

// A lab field estimated from a session's readings (estimate_lab_field()), and how well the
// stated attitudes explain them.
struct LabFieldEstimate {
  LabField lab_field;
  int n = 0;
  std::vector<double> residual_nT;  // |R_i Fr_i - B|, in the readings' order
  double rms_residual_nT = 0;
  double max_residual_nT = 0;
  double rms_angle_deg = 0;  // rms angle between R_i Fr_i and B
};

// Model attitude: what the lab field and the fitted A say about the installation.
// For A = S C Q0 (scale factors S, non-orthogonality C, mounting rotation Q0), Q = Q0 when C = I;
// a non-orthogonal C adds its antisymmetric part, about half of its angles.
struct FrameAlignment {
  Mat3 rotation = Mat3::Identity();  // Q, the rotation closest to A (polar factor, det +1)
  double angle_deg = 0;              // rotation angle of Q: between sensor and table frames
  Vec3 axis = Vec3::UnitZ();         // unit rotation axis of Q (sensor frame)
};
struct AttitudeModel {
  LabField lab_field;
  FrameAlignment frame;
  std::string chain;  // the kinematic chain the rotations were made with, e.g. "+z,+x,+y"
};

// One correction for the deployed sensor (fit.h compose_corrections()): the sensor's own
// calibration (M_s, b_s, from the reference phase) after the carrier compensation (M_c, b_c):
//   F^ = M_s (M_c (Fm - b_c) - b_s) = M (Fm - b),  M = M_s M_c,  b = b_c + M_c^-1 b_s.
// Stage errors are total-field errors against the true field |F| = |B_lab|, per set.
struct CompositionStage {
  std::string name;  // "raw", "sensor", "carrier", "composed"
  ErrorStats fit;
  ErrorStats test;
};
struct Composition {
  Model sensor_model = Model::kAttitude;  // attitude or scalar
  std::string sensor_source;              // e.g. "session 3 reference phase"
  Mat3 sensor_M = Mat3::Identity();
  Vec3 sensor_b = Vec3::Zero();
  Mat3 M = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  // raw: |Fm| - |F|; sensor: |M_s (Fr - b_s)| - |F| on the reference readings Fr; carrier:
  // |M_c (Fm - b_c)| - |F| (the carrier removed, the sensor's errors kept); composed:
  // |M (Fm - b)| - |F|.
  std::vector<CompositionStage> stages;
};

struct ReadingResult {
  std::string label;
  ReadingSet set = ReadingSet::kFit;
  double before_nT = 0;                    // |Fm| - |F|
  double after_nT = 0;                     // |F^| - |F|
  std::optional<double> cv_after_nT;       // after error when this reading was left out
  std::optional<Vec3> vector_residual_nT;  // F^ - F where F is a vector
  bool outlier = false;
};

struct FitResult {
  Model model = Model::kAffine;
  Loss loss = Loss::kL2;
  double loss_scale_nT = 0;      // the robust loss's scale a used, nT; 0 for l2
  bool loss_scale_auto = false;  // a was estimated from the data (FitOptions::loss_scale_nT)

  Mat3 A = Mat3::Identity();  // affine only (identity for scalar): Fm = A F + b
  Mat3 M = Mat3::Identity();  // correction: F^ = M (Fm - b)
  Vec3 b = Vec3::Zero();
  std::optional<Decomposition> decomposition;  // affine only

  std::vector<Parameter> parameters;
  // affine: of the design [F 1] (n x 4) with every column scaled to unit norm; scalar: of the
  // Jacobian at the solution (n x 9) with unit-norm columns. sigma_max / sigma_min.
  double condition_number = 0;
  // scalar only: fraction of the sphere the measured directions cover, 0..1: the share of the
  // 20 (equal-area) faces of an icosahedron that the directions of Fm - b fall into.
  std::optional<double> sphere_coverage;

  std::vector<ReadingResult> readings;
  SetSummary fit_set;
  std::optional<SetSummary> test_set;
  std::optional<SetSummary> cross_validation;
  std::string cross_validation_method;  // "leave-one-out" or "10-fold"

  std::vector<std::string> outliers;  // labels
  std::vector<std::string> warnings;  // human-readable
  SolverSummary summary;

  std::optional<AttitudeModel> attitude;             // model attitude
  std::optional<OrthogonalityResult> orthogonality;  // model orthogonality
  std::optional<Composition> composition;            // when a sensor calibration was composed
  // When the lab field (attitude, composition) was estimated from a session: that estimate.
  std::optional<LabFieldEstimate> lab_field_estimate;
  // The parameters' full covariance, rows and columns in the order of `parameters` (the same
  // s^2 (J^T W J)^-1 their std_error is the root of the diagonal of). Affine path: the rows of
  // A with their b are independent and share the 4x4 block of the design (equal noise per
  // axis). Absent for fits stored before it was kept, and for orthogonality fits.
  std::optional<Eigen::MatrixXd> covariance;
  // A fit with a thermal model (FitOptions::thermal): A and b above are its values at T0.
  std::optional<ThermalResult> thermal{};
  // What was done about the lab field's drift (issue 28); none for fits stored before it was.
  std::optional<DriftRecord> drift{};
};

// Fits `options.model` (affine or scalar) to the readings of set `fit`; evaluates every
// reading. Throws DataError when the data cannot determine the model, std::invalid_argument on
// invalid options or on the models that have their own entry point (attitude: fit_attitude();
// orthogonality: fit_orthogonality()).
FitResult fit(const std::vector<ReadingPair>& readings, const FitOptions& options);
// The same from the readings as columns, held once: the fit set is a view of them when every
// reading is in it. The same numbers to the bit as fit() of the same pairs.
FitResult fit(const ReadingColumns& readings, const FitOptions& options);

// The per-reading results of fit() for its correction F^ = M (Fm - b): label, set, before,
// after and the vector residual, the same numbers to the bit (not cv_after_nT nor outlier,
// which need the fit itself). A stored fit's readings are made again with it (db, schema v5).
std::vector<ReadingResult> evaluate(const std::vector<ReadingPair>& readings, const Mat3& M,
                                    const Vec3& b);

// A reading with the rotation of its attitude (sensor -> table, drivers::attitude_rotation()):
// what the attitude model and the lab-field estimate need.
struct OrientedReading {
  std::string label;
  ReadingSet set = ReadingSet::kFit;
  Attitude attitude;
  Mat3 rotation = Mat3::Identity();
  Vec3 measured_nT = Vec3::Zero();
  // The lab field's variation at the reading's time, table frame (a reference magnetometer's,
  // issue 28): the reading saw the lab field plus this.
  Vec3 lab_variation_nT = Vec3::Zero();
};

// Model attitude: the affine fit of Fm = A F + b with F = R^T B_lab (options.lab_field, which
// is required), so that the rotation between sensor and table is part of A. Same statistics as
// the affine fit, plus result.attitude. Throws DataError when the attitudes do not determine the
// model (fewer than 4, or all sensor-frame fields R^T B in one plane), with a message that says
// so in terms of attitudes; the thresholds are the affine path's, so that it refuses exactly what
// fit() would. Attitudes count as distinct by their (phi, gamma, theta), as in fit(). Throws
// std::invalid_argument unless options.model is attitude and the options are valid. Warns when
// the lab field's stated |std_error| exceeds the fit's RMS total-field error (an error of |B|
// scales A without leaving a residual).
FitResult fit_attitude(const std::vector<OrientedReading>& readings, const FitOptions& options,
                       const std::string& chain);

// The attitude model when the lab field's variation through the run is known (a reference
// magnetometer's or revisits' drift, issue 28) but not the field when the run began: B, the
// field that the variation starts from, is estimated with A and b (attitude_start.cpp). Its
// direction only: an error of |B| scales A without a residual (above), so |B| stays
// options.lab_field's. result.attitude->lab_field is the estimate, its source saying so.
FitResult fit_attitude_from_start(const std::vector<OrientedReading>& readings,
                                  const FitOptions& options, const std::string& chain);

// The rotation closest to A and its angle. Throws std::invalid_argument when A is not finite.
FrameAlignment frame_alignment(const Mat3& A);

// The lab field from readings of a sensor taken as ideal (LabFieldEstimate above): B = mean_i
// R_i Fr_i, with the standard error of the mean per axis, and how well the attitudes explain the
// readings: the residuals |R_i Fr_i - B|. Throws DataError with fewer than 2 readings.
LabFieldEstimate estimate_lab_field(const std::vector<OrientedReading>& readings,
                                    const std::string& source);

// The sensor's own calibration `sensor` (attitude or scalar, M_s and b_s) composed after the
// carrier compensation `carrier` (affine: M_c, b_c), as documented at Composition, and the stage
// errors on the session's readings: for each pair, Fr = pair.reference_nT (the raw reference
// reading, required) and Fm = pair.measured_nT, against true_total_nT. Throws
// std::invalid_argument when a pair has no reference vector, when sensor is not attitude or
// scalar, carrier not affine, or true_total_nT not positive.
Composition compose_corrections(const FitResult& sensor, const FitResult& carrier,
                                const std::vector<ReadingPair>& pairs, double true_total_nT,
                                const std::string& sensor_source);

// A stored form of a plane-scan fit: model orthogonality, parameters "a", "b", "c" (degrees,
// with their standard errors) and C11..C33 (standard errors propagated from the angles' to first
// order), the orthogonality result, no readings.
FitResult orthogonality_fit_result(const OrthogonalityResult& result, double seconds);

// F^ = M (Fm - b).
Vec3 correct(const Mat3& M, const Vec3& b, const Vec3& measured_nT);

}  // namespace rig::solver
