#include "rig/solver/prediction.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "rig/solver/data_error.h"
#include "scalar.h"

namespace rig::solver {

namespace {

constexpr double kArcsecondsPerRadian = 180.0 * 3600.0 / 3.14159265358979323846;

bool positive_finite(const Vec3& v, bool zero_allowed) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v(k)) || v(k) < 0 || (!zero_allowed && v(k) == 0)) return false;
  return true;
}

// Per-reading variance of each axis of the mean of `samples`, the reference's added when it
// is a reading too (A = I: the residual Fm - A Fr - b has both errors, axis by axis).
Vec3 residual_variance(const DesignNoise& noise, int samples) {
  const Vec3 sigma = noise.sensor.of_mean(samples);
  Vec3 variance = sigma.cwiseProduct(sigma);
  return noise.noisy_reference ? Vec3(2.0 * variance) : variance;
}

// (J^T W J)^-1, refused when singular: the attitudes cannot separate the parameters. Scaled
// to a unit diagonal first, so that nT^2 of A's columns and 1 of b's do not count. At most
// 12 x 12, so on the stack: rig design's exchange inverts one for every swap it considers.
Eigen::MatrixXd invert_information(const Eigen::MatrixXd& information, const char* model) {
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 12, 12>;
  const Eigen::VectorXd diagonal = information.diagonal();
  const auto singular = [&] {
    return DataError(std::string("the fit attitudes cannot determine the ") + model +
                     " model's parameters: their design is singular");
  };
  if (!(diagonal.minCoeff() > 0)) throw singular();
  const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
  const Small scaled = scale.asDiagonal() * information * scale.asDiagonal();
  const Eigen::LDLT<Small> ldlt(scaled);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12)) throw singular();
  const Small inverse = ldlt.solve(Small::Identity(scaled.rows(), scaled.cols()));
  return scale.asDiagonal() * inverse * scale.asDiagonal();
}

// Affine and attitude: each output axis j is a linear model in [F 1] with its own noise, so
// the 12 x 12 information is three independent 4 x 4 blocks (A_j1..A_j3, b_j).
Eigen::MatrixXd affine_information(const DesignPoint& p, const DesignNoise& noise) {
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(12, 12);
  Eigen::Vector4d row;
  row << p.field_nT, 1.0;
  const Eigen::Matrix4d block = row * row.transpose();
  const Vec3 variance = residual_variance(noise, p.samples);
  for (int j = 0; j < 3; ++j) {
    const int index[4] = {3 * j, 3 * j + 1, 3 * j + 2, 9 + j};
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) information(index[k], index[l]) = block(k, l) / variance(j);
  }
  return information;
}

// The after error's gradient in the affine parameters at A = I, b = 0: F^ = A^-1 (Fm - b),
// so d|F^| = -u^T (dA F + db).
Eigen::VectorXd affine_gradient(const Vec3& field) {
  const Vec3 u = field.normalized();
  Eigen::VectorXd g(12);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) g(3 * j + k) = -u(j) * field(k);
    g(9 + j) = -u(j);
  }
  return g;
}

// Scalar: e = |M (Fm - b)| - |F| with M upper triangular; at M = I, b = 0 and y = Fm = |F| u,
// de/dM_jk = |F| u_j u_k and de/db = -u. The residual's noise is the reading's along u.
Eigen::VectorXd scalar_gradient(const Vec3& field) {
  const Vec3 u = field.normalized();
  const double total = field.norm();
  Eigen::VectorXd g(9);
  for (int e = 0; e < 6; ++e)
    g(e) = total * u(internal::kUpperEntries[e][0]) * u(internal::kUpperEntries[e][1]);
  g.tail<3>() = -u;
  return g;
}

double along_field_variance(const Vec3& field, const DesignNoise& noise, int samples) {
  const Vec3 u = field.normalized();
  return u.cwiseProduct(u).dot(residual_variance(noise, samples));
}

Eigen::MatrixXd scalar_information(const DesignPoint& p, const DesignNoise& noise) {
  const Eigen::VectorXd g = scalar_gradient(p.field_nT);
  return g * g.transpose() / along_field_variance(p.field_nT, noise, p.samples);
}

Eigen::MatrixXd design_covariance(Model model, const std::vector<DesignPoint>& points,
                                  const DesignNoise& noise) {
  const Eigen::Index size = model == Model::kScalar ? 9 : 12;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(size, size);
  for (const DesignPoint& p : points)
    if (p.set == ReadingSet::kFit) information += point_information(model, p, noise);
  return information_covariance(model, information);
}

std::vector<Parameter> nominal_parameters(Model model, const Eigen::MatrixXd& covariance) {
  std::vector<Parameter> out;
  const auto add = [&](std::string name, double value) {
    const auto i = static_cast<Eigen::Index>(out.size());
    out.push_back({std::move(name), value, std::sqrt(covariance(i, i))});
  };
  if (model == Model::kScalar) {
    for (const auto& [j, k] : internal::kUpperEntries)
      add("M" + std::to_string(j + 1) + std::to_string(k + 1), j == k ? 1.0 : 0.0);
  } else {
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        add("A" + std::to_string(j + 1) + std::to_string(k + 1), j == k ? 1.0 : 0.0);
  }
  for (int j = 0; j < 3; ++j) add("b" + std::to_string(j + 1), 0.0);
  return out;
}

// The rotation's small angles from A's antisymmetric part: w_x = (A32 - A23) / 2, and so on;
// entries of different rows are independent.
Vec3 installation_angle_std_error_arcsec(const Eigen::MatrixXd& covariance) {
  const auto var = [&](int j, int k) { return covariance(3 * j + k, 3 * j + k); };
  const Vec3 radians(std::sqrt(var(2, 1) + var(1, 2)) / 2, std::sqrt(var(0, 2) + var(2, 0)) / 2,
                     std::sqrt(var(1, 0) + var(0, 1)) / 2);
  return radians * kArcsecondsPerRadian;
}

std::optional<double> test_after_rms(Model model, const std::vector<DesignPoint>& points,
                                     const DesignNoise& noise, const Eigen::MatrixXd& covariance) {
  double sum = 0;
  int n = 0;
  for (const DesignPoint& p : points) {
    if (p.set != ReadingSet::kTest) continue;
    const Eigen::VectorXd g =
        model == Model::kScalar ? scalar_gradient(p.field_nT) : affine_gradient(p.field_nT);
    sum += along_field_variance(p.field_nT, noise, p.samples) + g.dot(covariance * g);
    ++n;
  }
  if (n == 0) return std::nullopt;
  return std::sqrt(sum / n);
}

}  // namespace

Vec3 SampleNoise::of_mean(int samples) const {
  const double n = samples > 0 ? samples : 1;
  return (white_nT.cwiseProduct(white_nT) / n + floor_nT.cwiseProduct(floor_nT)).cwiseSqrt();
}

Eigen::MatrixXd point_information(Model model, const DesignPoint& point, const DesignNoise& noise) {
  return model == Model::kScalar ? scalar_information(point, noise)
                                 : affine_information(point, noise);
}

Eigen::MatrixXd information_covariance(Model model, const Eigen::MatrixXd& information) {
  return invert_information(information, std::string(to_string(model)).c_str());
}

Prediction predict_uncertainty(Model model, const std::vector<DesignPoint>& points,
                               const DesignNoise& noise) {
  if (model == Model::kOrthogonality)
    throw std::invalid_argument(
        "no design prediction for the orthogonality model: a plane scan's uncertainty is that "
        "of its sinusoids");
  if (!positive_finite(noise.sensor.white_nT, false) ||
      !positive_finite(noise.sensor.floor_nT, true))
    throw std::invalid_argument("the sensor's noise must be positive and finite, nT");
  for (const DesignPoint& p : points)
    if (!(p.field_nT.norm() > 0) || !p.field_nT.allFinite())
      throw std::invalid_argument("a design point's field must be finite and not zero");
  Prediction out;
  out.model = model;
  out.covariance = design_covariance(model, points, noise);
  out.parameters = nominal_parameters(model, out.covariance);
  if (model == Model::kAttitude)
    out.installation_angle_std_error_arcsec = installation_angle_std_error_arcsec(out.covariance);
  out.test_after_rms_nT = test_after_rms(model, points, noise, out.covariance);
  return out;
}

}  // namespace rig::solver
