#include "design_check.h"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "rig/solver/data_error.h"

namespace rig::procedures::internal {

namespace {

// Above this the design is numerically singular: no fit can separate the parameters.
constexpr double kDegenerateCondition = 1e8;

// Affine (paper eq. 15, Fm = A F + b): per output axis a linear model in [F 1], so the design
// is the n x 4 matrix of rows [F^T 1].
Eigen::MatrixXd affine_design(const std::vector<Eigen::Vector3d>& field) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(field.size()), 4);
  for (std::size_t i = 0; i < field.size(); ++i) {
    design.row(static_cast<Eigen::Index>(i)) << field[i].transpose(), 1.0;
  }
  return design;
}

// Scalar (|M (Fm - b)| = |F|): the Jacobian of |M y| with respect to the 6 entries of the upper
// triangular M and to b, at M = I, b = 0 and unit y = u: rows [u_j u_k (j <= k), -u^T].
Eigen::MatrixXd scalar_design(const std::vector<Eigen::Vector3d>& field) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(field.size()), 9);
  for (std::size_t i = 0; i < field.size(); ++i) {
    const Eigen::Vector3d& u = field[i];
    design.row(static_cast<Eigen::Index>(i)) << u(0) * u(0), u(0) * u(1), u(0) * u(2), u(1) * u(1),
        u(1) * u(2), u(2) * u(2), -u(0), -u(1), -u(2);
  }
  return design;
}

std::string format_g(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

// Condition number of `design` with each column scaled to unit norm, as the solver reports it
// (solver/src/affine.cpp, scalar.cpp): units and the field's magnitude do not count.
double normalised_condition(Eigen::MatrixXd design) {
  for (Eigen::Index k = 0; k < design.cols(); ++k) {
    const double norm = design.col(k).norm();
    if (norm == 0) return std::numeric_limits<double>::infinity();
    design.col(k) /= norm;
  }
  if (design.rows() < design.cols()) return std::numeric_limits<double>::infinity();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design);
  const auto& sigma = svd.singularValues();
  const double smallest = sigma(sigma.size() - 1);
  return smallest > 0 ? sigma(0) / smallest : std::numeric_limits<double>::infinity();
}

std::vector<Eigen::Matrix3d> fit_rotations(const std::vector<PlannedAttitude>& attitudes,
                                           const drivers::RigProfile& profile, DesignCheck& check) {
  std::vector<Eigen::Matrix3d> rotations;
  for (const PlannedAttitude& a : attitudes) {
    if (a.set == solver::ReadingSet::kTest) {
      ++check.test_attitudes;
      continue;
    }
    ++check.fit_attitudes;
    rotations.push_back(drivers::attitude_rotation(profile.kinematics, a.attitude));
  }
  return rotations;
}

int count_distinct(const std::vector<Eigen::Matrix3d>& rotations) {
  std::set<std::array<long long, 9>> seen;
  for (const Eigen::Matrix3d& r : rotations) {
    std::array<long long, 9> key{};
    for (int k = 0; k < 9; ++k)
      key[static_cast<std::size_t>(k)] = std::llround(r(k / 3, k % 3) * 1e6);
    seen.insert(key);
  }
  return static_cast<int>(seen.size());
}

namespace {

// The affine model is fitted on a design of paper eq. 15; a plane scan measures the sensor's
// own axes and is not such a design, so it is worth a word.
void warn_plane_scan_model(const Procedure& procedure, Problems& warnings) {
  if (procedure.plane_scan_generators.empty() || procedure.fit.model != solver::Model::kAffine)
    return;
  warnings.add(procedure.plane_scan_generators.front().line,
               "a plane scan is for [fit] model = \"orthogonality\" (the sensor's own axes); the "
               "affine model takes its points as ordinary attitudes, most of them repeated (0 and "
               "360, the return pass), which is not a calibration design");
}

// What the design predicts (solver prediction.h), when the profile has a noise model. The
// paired affine model's references are readings of the same sensor: errors in variables.
void predict(const Procedure& procedure, const std::vector<PlannedAttitude>& attitudes,
             const drivers::RigProfile& profile, DesignCheck& check) {
  const drivers::MagnetometerProfile& sensor = profile.magnetometer;
  if (!sensor.noise_nT) return;
  std::string basis;
  const Eigen::Vector3d lab = prediction_field(procedure, profile, basis);
  std::vector<solver::DesignPoint> points;
  for (const PlannedAttitude& a : attitudes) {
    const Eigen::Matrix3d r = drivers::attitude_rotation(profile.kinematics, a.attitude);
    points.push_back({r.transpose() * lab, a.set, procedure.sampling.samples_per_attitude});
  }
  const solver::DesignNoise noise = prediction_noise(procedure.fit.model, profile);
  const bool paired = noise.noisy_reference;
  try {
    check.prediction = solver::predict_uncertainty(procedure.fit.model, points, noise);
  } catch (const solver::DataError&) {
    return;  // the condition check above has said why the design cannot determine the model
  }
  check.prediction_basis =
      std::string(paired ? "paired readings (the reference phase's noise included), "
                         : "one phase against a stated field, ") +
      std::to_string(procedure.sampling.samples_per_attitude) +
      " samples an attitude, the profile's noise model, " + basis;
}

}  // namespace

Eigen::Vector3d prediction_field(const Procedure& procedure, const drivers::RigProfile& profile,
                                 std::string& basis) {
  if (profile.site) {
    basis = "the lab field of the profile's [site]";
    return profile.site->lab_field_nT;
  }
  basis = "the procedure's lab field direction at 50000 nT (no [site] in the profile)";
  return 50000.0 * procedure.lab_field.direction();
}

DesignCheck check_design(const Procedure& procedure, const std::vector<PlannedAttitude>& attitudes,
                         const drivers::RigProfile& profile, Problems& errors, Problems& warnings) {
  warn_plane_scan_model(procedure, warnings);
  if (procedure.fit.model == solver::Model::kOrthogonality)
    return check_scan_design(procedure, attitudes, profile, errors, warnings);
  // The attitude model is the affine one with R^T B_lab as the reference (solver fit.h): the
  // same unknowns and the same design.
  const bool affine = procedure.fit.model == solver::Model::kAffine ||
                      procedure.fit.model == solver::Model::kAttitude;
  const std::string model(solver::to_string(procedure.fit.model));
  const Eigen::Vector3d lab = procedure.lab_field.direction();
  DesignCheck check;
  const std::vector<Eigen::Matrix3d> rotations = fit_rotations(attitudes, profile, check);
  std::vector<Eigen::Vector3d> field;
  for (const Eigen::Matrix3d& r : rotations)
    field.push_back(r.transpose() * lab);  // what the sensor sees (kinematics.h)
  check.distinct_fit = count_distinct(rotations);
  // 12 unknowns, 3 equations per attitude (paper eq. 15; also the attitude model); the scalar
  // model has 9 unknowns and one equation per attitude.
  check.required_fit = affine ? 4 : 9;
  const int line = procedure.fit_model_line();
  if (check.distinct_fit < check.required_fit) {
    errors.add(line, "the " + model + " model needs at least " +
                         std::to_string(check.required_fit) +
                         " distinct fit attitudes, the procedure has " +
                         std::to_string(check.distinct_fit) + " (" +
                         std::to_string(check.fit_attitudes) + " in the fit set)");
    return check;
  }
  check.condition_number =
      normalised_condition(affine ? affine_design(field) : scalar_design(field));
  const std::string which = "the fit attitudes' design for the " + model +
                            " model (nominal field directions through the rig's kinematic chain)";
  if (!(check.condition_number <= kDegenerateCondition)) {
    errors.add(line,
               which + " is degenerate (condition number " + format_g(check.condition_number) +
                   "): the attitudes cannot determine the model; spread them in more directions");
  } else if (check.condition_number > procedure.fit.condition_warning) {
    warnings.add(line, which + " is poorly conditioned: condition number " +
                           format_g(check.condition_number) + " (above " +
                           format_g(procedure.fit.condition_warning) + ")");
  }
  if (check.condition_number <= kDegenerateCondition) predict(procedure, attitudes, profile, check);
  return check;
}

}  // namespace rig::procedures::internal

namespace rig::procedures {

solver::DesignNoise prediction_noise(solver::Model model, const drivers::RigProfile& profile) {
  const drivers::MagnetometerProfile& sensor = profile.magnetometer;
  // Both paired models fit against the reference phase's readings (the scalar one against
  // their totals), so those carry the sensor's noise too; the attitude model's reference is
  // R^T B, stated.
  const bool paired = model == solver::Model::kAffine || model == solver::Model::kScalar;
  return {{sensor.noise_nT.value(), sensor.averaging_floor_nT}, paired};
}

}  // namespace rig::procedures
