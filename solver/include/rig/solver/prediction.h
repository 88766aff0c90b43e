// The uncertainty a design will give before it is run (issue 27): the parameters' standard
// errors and the total-field error on the test attitudes that a procedure's attitudes, its
// samples per step and the sensor's noise predict, for the affine, scalar and attitude models.
//
// Linearised at the nominal sensor (A = M = I, b = 0), weighted least squares: the covariance
// is (J^T W J)^-1 with W the inverse variance of each residual, as the fits' own covariance is
// (fit.h FitResult::covariance), but with the noise model's variances in place of the
// residuals' s^2. Exact for the affine and attitude models (linear in A and b), first order for
// the scalar model; the sensor's true A is not known before the run, and an A within a few
// percent of I changes the figures by as much.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rig/solver/fit.h"
#include "rig/solver/reading.h"

namespace rig::solver {

// A magnetometer's noise, per axis, nT: the white sigma of one sample, and the floor that
// averaging does not go below (the Allan-deviation minimum; 0 when averaging always helps).
// The mean of n samples has sigma sqrt(white^2 / n + floor^2).
struct SampleNoise {
  Vec3 white_nT = Vec3::Zero();
  Vec3 floor_nT = Vec3::Zero();
  Vec3 of_mean(int samples) const;
};

// One attitude of a design: the field the sensor sees there without the carrier (F = R^T B,
// drivers::attitude_rotation), the set it is in, and how many samples each reading averages.
struct DesignPoint {
  Vec3 field_nT = Vec3::Zero();
  ReadingSet set = ReadingSet::kFit;
  int samples = 1;
};

struct DesignNoise {
  SampleNoise sensor;
  // The reference is a reading of the same kind of noise (the paired model's reference phase:
  // errors in variables), not a stated field (attitude: R^T B; scalar: the site's |B|).
  bool noisy_reference = false;
};

struct Prediction {
  Model model = Model::kAffine;
  // Named as the fit names them (A11..A33, b1..b3; M11..M33 upper, b1..b3), value the nominal
  // sensor's, std_error predicted: dimensionless for A and M, nT for b.
  std::vector<Parameter> parameters;
  Eigen::MatrixXd covariance;  // in the order of `parameters`
  // attitude: the small rotation between sensor and table, about the sensor's x, y, z, from
  // A's antisymmetric part (frame_alignment), 1 sigma in arcseconds.
  std::optional<Vec3> installation_angle_std_error_arcsec;
  // The RMS over the test attitudes of the after error's predicted sigma: each test reading's
  // own noise along the field (and its reference's, when noisy) with the parameters' error
  // propagated. None without test attitudes.
  std::optional<double> test_after_rms_nT;
};

// Throws DataError when the fit attitudes cannot determine the model (fewer than it needs, or
// a singular design), std::invalid_argument for the orthogonality model (a plane scan's own
// uncertainty is its sinusoids') or a noise that is not positive and finite.
Prediction predict_uncertainty(Model model, const std::vector<DesignPoint>& points,
                               const DesignNoise& noise);

// The information one fit point adds, J_i^T W_i J_i (12 x 12 for affine and attitude, 9 x 9 for
// scalar, in the order of Prediction::parameters): a design's information is the sum over its
// fit points and its covariance the inverse, so an exchange algorithm (procedures' design.h)
// adds and removes points without rebuilding the design. Same preconditions as
// predict_uncertainty; the point's set is not looked at.
Eigen::MatrixXd point_information(Model model, const DesignPoint& point, const DesignNoise& noise);
// The covariance of a design's summed information; throws DataError when it is singular.
Eigen::MatrixXd information_covariance(Model model, const Eigen::MatrixXd& information);

// Predicted beside achieved (issue 27, prediction_achieved.cpp): a fit's standard errors (s^2
// from its residuals) against the ones the noise model predicts for the same design. With only
// the modelled noise their ratio is 1 within s's own scatter (about 1 / sqrt(2 dof): 9 % for
// sphere24's affine fit, 18 % for a 24-attitude scalar fit); above kUnexplainedErrorRatio the
// residuals hold an error the noise model does not have (drift, attitude error, motion).
inline constexpr double kUnexplainedErrorRatio = 2.0;
struct StdErrorComparison {
  std::string name;  // the fit's and the prediction's (A11, M12, b3, ...)
  double predicted = 0;
  double achieved = 0;
  double ratio() const { return predicted > 0 ? achieved / predicted : 0.0; }
};
// The parameters both have, in the fit's order; std::invalid_argument when the models differ.
std::vector<StdErrorComparison> compare_std_errors(const Prediction& prediction, Model fitted,
                                                   const std::vector<Parameter>& achieved);

}  // namespace rig::solver
