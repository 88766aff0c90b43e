#include "thermal_total.h"

#include <Eigen/Dense>
#include <cmath>

#include "rig/solver/data_error.h"
#include "scalar.h"

namespace rig::solver::internal {
namespace {

constexpr int kMaxIterations = 50;
constexpr int kMaxHalvings = 30;

// Where b0, b1, b2 and s1 start in the unknowns of an order-q model.
struct Layout {
  int q;
  Eigen::Index b0() const { return 6; }
  Eigen::Index b1() const { return 9; }
  Eigen::Index b2() const { return 12; }
  Eigen::Index s1() const { return 9 + 3 * q; }
  Eigen::Index size() const { return 12 + 3 * q; }
};

Eigen::VectorXd pack(const Mat3& m0, const ThermalFit& f, const Layout& at) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(at.size());
  for (std::size_t k = 0; k < kUpperEntries.size(); ++k)
    p(static_cast<Eigen::Index>(k)) = m0(kUpperEntries[k][0], kUpperEntries[k][1]);
  p.segment<3>(at.b0()) = f.b0;
  p.segment<3>(at.b1()) = f.b1;
  if (at.q == 2) p.segment<3>(at.b2()) = f.b2;
  p.segment<3>(at.s1()) = f.s1;
  return p;
}

Mat3 m0_of(const Eigen::VectorXd& p) {
  Mat3 m = Mat3::Zero();
  for (std::size_t k = 0; k < kUpperEntries.size(); ++k)
    m(kUpperEntries[k][0], kUpperEntries[k][1]) = p(static_cast<Eigen::Index>(k));
  return m;
}

// e = |M0 v| - |F| with v = (Fm - b(T)) / g, and (with j) its derivatives: w = u / |u|,
//   de/dM0(r,c) = w_r v_c;  de/db_k,i = -(M0^T w)_i dT^k / g_i;  de/ds1_i = -(M0^T w)_i v_i dT /
//   g_i.
void linearise(const std::vector<ThermalReading>& readings, const Layout& at, double t0,
               const Eigen::VectorXd& p, Eigen::MatrixXd* j, Eigen::VectorXd& r) {
  const Eigen::Index n = static_cast<Eigen::Index>(readings.size());
  if (j) j->setZero(n, at.size());
  r.resize(n);
  const Mat3 m0 = m0_of(p);
  for (Eigen::Index m = 0; m < n; ++m) {
    const ThermalReading& x = readings[static_cast<std::size_t>(m)];
    const double dt = x.temperature_c - t0;
    const Vec3 g = Vec3::Ones() + dt * p.segment<3>(at.s1());
    Vec3 b = p.segment<3>(at.b0()) + dt * p.segment<3>(at.b1());
    if (at.q == 2) b += dt * dt * p.segment<3>(at.b2());
    const Vec3 v = (x.measured_nT - b).cwiseQuotient(g);
    const Vec3 u = m0 * v;
    const double norm = u.norm();
    r(m) = norm - x.reference_nT.norm();
    if (!j) continue;
    const Vec3 w = u / norm;
    const Vec3 wm = (m0.transpose() * w).cwiseQuotient(g);
    for (std::size_t k = 0; k < kUpperEntries.size(); ++k)
      (*j)(m, static_cast<Eigen::Index>(k)) = w(kUpperEntries[k][0]) * v(kUpperEntries[k][1]);
    for (Eigen::Index i = 0; i < 3; ++i) {
      (*j)(m, at.b0() + i) = -wm(i);
      (*j)(m, at.b1() + i) = -wm(i) * dt;
      if (at.q == 2) (*j)(m, at.b2() + i) = -wm(i) * dt * dt;
      (*j)(m, at.s1() + i) = -wm(i) * v(i) * dt;
    }
  }
}

Eigen::MatrixXd covariance_at(const Eigen::MatrixXd& j, const Eigen::VectorXd& r) {
  const double variance = r.squaredNorm() / static_cast<double>(j.rows() - j.cols());
  return (j.transpose() * j).inverse() * variance;
}

}  // namespace

ThermalFit fit_thermal_total(const std::vector<ThermalReading>& readings, ThermalOrder order,
                             double t0_c) {
  const Layout at{static_cast<int>(order)};
  if (readings.size() < static_cast<std::size_t>(at.size() + 4))
    throw DataError("a scalar thermal model needs at least " + std::to_string(at.size() + 4) +
                    " readings, and there are " + std::to_string(readings.size()));
  Eigen::Matrix3Xd measured(3, static_cast<Eigen::Index>(readings.size()));
  Eigen::VectorXd total(measured.cols());
  for (std::size_t m = 0; m < readings.size(); ++m) {
    measured.col(static_cast<Eigen::Index>(m)) = readings[m].measured_nT;
    total(static_cast<Eigen::Index>(m)) = readings[m].reference_nT.norm();
  }
  check_not_planar(measured);
  Mat3 m0;
  ThermalFit fit;
  fit.order = order;
  fit.t0_c = t0_c;
  fit.form = ThermalForm::kTotal;
  algebraic_ellipsoid_start(measured, total, &m0, &fit.b0);
  Eigen::VectorXd p = pack(m0, fit, at);
  Eigen::MatrixXd j;
  Eigen::VectorXd r, trial_r;
  linearise(readings, at, t0_c, p, &j, r);
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::VectorXd step = j.colPivHouseholderQr().solve(-r);
    // Halved until the cost falls: the start may be far enough for a full step to overshoot.
    double scale = 1.0;
    Eigen::VectorXd next = p + step;
    for (int h = 0; h < kMaxHalvings; ++h, scale *= 0.5) {
      next = p + scale * step;
      linearise(readings, at, t0_c, next, nullptr, trial_r);
      if (trial_r.squaredNorm() <= r.squaredNorm()) break;
    }
    const bool small =
        (scale * step).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + p.cwiseAbs().maxCoeff());
    p = next;
    fit.iterations = it + 1;
    linearise(readings, at, t0_c, p, &j, r);
    if (small) break;
  }
  const Eigen::VectorXd se = covariance_at(j, r).diagonal().cwiseSqrt();
  m0 = m0_of(p);
  fit.a = m0.inverse();
  fit.b0 = p.segment<3>(at.b0());
  fit.b1 = p.segment<3>(at.b1());
  fit.s1 = p.segment<3>(at.s1());
  fit.b0_se = se.segment<3>(at.b0());
  fit.b1_se = se.segment<3>(at.b1());
  fit.s1_se = se.segment<3>(at.s1());
  if (at.q == 2) {
    fit.b2 = p.segment<3>(at.b2());
    fit.b2_se = se.segment<3>(at.b2());
  }
  fit.a_se = Mat3::Zero();  // the unknowns are M0's: fit_thermal_model's parameters carry theirs
  fit.rms_nT = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  const Eigen::VectorXd norms = j.colwise().norm();
  const Eigen::VectorXd sv =
      Eigen::JacobiSVD<Eigen::MatrixXd>(j * norms.cwiseInverse().asDiagonal()).singularValues();
  fit.condition_number = sv(0) / sv(sv.size() - 1);
  return fit;
}

Eigen::MatrixXd thermal_total_covariance(const std::vector<ThermalReading>& readings,
                                         const ThermalFit& fit) {
  const Layout at{static_cast<int>(fit.order)};
  Eigen::MatrixXd j;
  Eigen::VectorXd r;
  linearise(readings, at, fit.t0_c, pack(fit.a.inverse(), fit, at), &j, r);
  return covariance_at(j, r);
}

}  // namespace rig::solver::internal
