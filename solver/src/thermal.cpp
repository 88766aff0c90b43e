#include "rig/solver/thermal.h"

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <sstream>

#include "rig/solver/data_error.h"
#include "rig/solver/thermal_fit.h"
#include "thermal_total.h"

namespace rig::solver {

namespace {

constexpr int kMaxIterations = 20;

std::set<double> points_of(const std::vector<ThermalReading>& readings) {
  std::set<double> points;
  for (const auto& r : readings) points.insert(r.point_c);
  return points;
}

// One axis: parameters [a0 a1 a2 s1 b0 b1 (b2)].
struct AxisFit {
  Eigen::VectorXd p;
  Eigen::VectorXd se;
  double rss = 0.0;
  int iterations = 0;
  double condition_number = 0.0;
};

// The residuals r and the Jacobian j of one axis' model at parameters p.
void linearise(const std::vector<ThermalReading>& readings, Eigen::Index axis, int order, double t0,
               const Eigen::VectorXd& p, Eigen::MatrixXd& j, Eigen::VectorXd& r) {
  const Eigen::Index n = static_cast<Eigen::Index>(readings.size());
  j.resize(n, 5 + order);
  r.resize(n);
  for (Eigen::Index m = 0; m < n; ++m) {
    const ThermalReading& x = readings[static_cast<std::size_t>(m)];
    const double dt = x.temperature_c - t0;
    const double af = p.head<3>().dot(x.reference_nT);
    const double g = 1.0 + p(3) * dt;
    j.row(m).head<3>() = g * x.reference_nT.transpose();
    j(m, 3) = dt * af;
    j(m, 4) = 1.0;
    j(m, 5) = dt;
    if (order == 2) j(m, 6) = dt * dt;
    double model = g * af + p(4) + p(5) * dt;
    if (order == 2) model += p(6) * dt * dt;
    r(m) = x.measured_nT(axis) - model;
  }
}

// s^2 (J^T J)^-1 at the solution.
Eigen::MatrixXd axis_covariance(const Eigen::MatrixXd& j, const Eigen::VectorXd& r) {
  const double variance = r.squaredNorm() / static_cast<double>(j.rows() - j.cols());
  return (j.transpose() * j).inverse() * variance;
}

AxisFit fit_axis(const std::vector<ThermalReading>& readings, Eigen::Index axis, int order,
                 double t0) {
  const Eigen::Index k = 5 + order;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(k);
  Eigen::MatrixXd j;
  Eigen::VectorXd r;
  AxisFit out;
  for (int it = 0; it < kMaxIterations; ++it) {
    linearise(readings, axis, order, t0, p, j, r);
    const Eigen::VectorXd step = j.colPivHouseholderQr().solve(r);
    p += step;
    out.iterations = it + 1;
    if (step.cwiseAbs().maxCoeff() < 1e-13 * (1.0 + p.cwiseAbs().maxCoeff())) break;
  }
  linearise(readings, axis, order, t0, p, j, r);  // at the solution
  out.rss = r.squaredNorm();
  out.se = axis_covariance(j, r).diagonal().cwiseSqrt();
  out.p = p;
  const Eigen::VectorXd norms = j.colwise().norm();
  const Eigen::VectorXd sv =
      Eigen::JacobiSVD<Eigen::MatrixXd>(j * norms.cwiseInverse().asDiagonal()).singularValues();
  out.condition_number = sv(0) / sv(sv.size() - 1);
  return out;
}

}  // namespace

Mat3 ThermalFit::a_at(double t) const { return (Vec3::Ones() + (t - t0_c) * s1).asDiagonal() * a; }

Vec3 ThermalFit::b_at(double t) const {
  const double dt = t - t0_c;
  return b0 + dt * b1 + dt * dt * b2;
}

Vec3 ThermalFit::correct(const Vec3& measured, double t) const {
  return a_at(t).inverse() * (measured - b_at(t));
}

ThermalFit fit_thermal(const std::vector<ThermalReading>& readings, ThermalOrder order, double t0_c,
                       ThermalForm form) {
  const int q = static_cast<int>(order);
  const std::size_t points = points_of(readings).size();
  if (points < static_cast<std::size_t>(q + 1)) {
    throw DataError("a " + std::string(order == ThermalOrder::kLinear ? "linear" : "quadratic") +
                    " thermal model needs readings at " + std::to_string(q + 1) +
                    " temperature points or more, and these have " + std::to_string(points));
  }
  if (form == ThermalForm::kTotal) return internal::fit_thermal_total(readings, order, t0_c);
  if (readings.size() < static_cast<std::size_t>(5 + q + 4)) {
    throw DataError("a thermal model needs at least " + std::to_string(5 + q + 4) +
                    " readings, and there are " + std::to_string(readings.size()));
  }
  ThermalFit fit;
  fit.order = order;
  fit.t0_c = t0_c;
  double rss = 0.0;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const AxisFit f = fit_axis(readings, i, q, t0_c);
    fit.a.row(i) = f.p.head<3>().transpose();
    fit.s1(i) = f.p(3);
    fit.b0(i) = f.p(4);
    fit.b1(i) = f.p(5);
    fit.s1_se(i) = f.se(3);
    fit.a_se.row(i) = f.se.head<3>().transpose();
    fit.b0_se(i) = f.se(4);
    fit.b1_se(i) = f.se(5);
    if (q == 2) {
      fit.b2(i) = f.p(6);
      fit.b2_se(i) = f.se(6);
    }
    rss += f.rss;
    fit.iterations = std::max(fit.iterations, f.iterations);
    fit.condition_number = std::max(fit.condition_number, f.condition_number);
  }
  fit.rms_nT = std::sqrt(rss / (3.0 * static_cast<double>(readings.size())));
  return fit;
}

ThermalCrossValidation cross_validate_thermal(const std::vector<ThermalReading>& readings,
                                              ThermalOrder order, double t0_c, ThermalForm form) {
  ThermalCrossValidation cv;
  cv.order = order;
  double sum = 0.0;
  std::size_t count = 0;
  cv.after_nT.assign(readings.size(), 0.0);
  for (double point : points_of(readings)) {
    std::vector<ThermalReading> rest;
    std::vector<std::size_t> out;
    for (std::size_t m = 0; m < readings.size(); ++m) {
      if (readings[m].point_c == point)
        out.push_back(m);
      else
        rest.push_back(readings[m]);
    }
    const ThermalFit fit = fit_thermal(rest, order, t0_c, form);
    double point_sum = 0.0;
    for (std::size_t m : out) {
      const ThermalReading& r = readings[m];
      const double e = fit.correct(r.measured_nT, r.temperature_c).norm() - r.reference_nT.norm();
      cv.after_nT[m] = e;
      point_sum += e * e;
    }
    cv.points.push_back({point, std::sqrt(point_sum / static_cast<double>(out.size()))});
    sum += point_sum;
    count += out.size();
  }
  cv.rms_nT = std::sqrt(sum / static_cast<double>(count));
  return cv;
}

ThermalChoice choose_thermal_order(const std::vector<ThermalReading>& readings, double t0_c,
                                   ThermalForm form) {
  ThermalChoice choice;
  const std::size_t points = points_of(readings).size();
  std::ostringstream why;
  why.precision(3);
  if (points < 3) {
    why << "linear: " << points
        << " temperature points leave no point out to cross-validate with (3 needed)";
    choice.reason = why.str();
    return choice;
  }
  choice.linear = cross_validate_thermal(readings, ThermalOrder::kLinear, t0_c, form);
  if (points < 4) {
    why << "linear (unseen points predicted within " << choice.linear->rms_nT
        << " nT RMS); quadratic is not cross-validated: it needs 4 temperature points, 3 left "
           "when one is out, and these have "
        << points;
    choice.reason = why.str();
    return choice;
  }
  choice.quadratic = cross_validate_thermal(readings, ThermalOrder::kQuadratic, t0_c, form);
  const double lin = choice.linear->rms_nT, quad = choice.quadratic->rms_nT;
  if (quad < 0.9 * lin) {
    choice.order = ThermalOrder::kQuadratic;
    why << "quadratic: it predicts each temperature point left out within " << quad
        << " nT RMS, linear within " << lin
        << " nT: the offsets bend with temperature, and a line through the others misses them";
  } else {
    why << "linear: it predicts each temperature point left out within " << lin
        << " nT RMS, quadratic within " << quad << " nT, not 10 % better: the curvature is not "
        << "resolved above the noise";
  }
  choice.reason = why.str();
  return choice;
}

Eigen::MatrixXd thermal_covariance(const std::vector<ThermalReading>& readings,
                                   const ThermalFit& fit) {
  if (fit.form == ThermalForm::kTotal) return internal::thermal_total_covariance(readings, fit);
  const int q = static_cast<int>(fit.order);
  const Eigen::Index k = 5 + q;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(3 * k, 3 * k);
  for (Eigen::Index i = 0; i < 3; ++i) {
    Eigen::VectorXd p(k);
    p.head<6>() << fit.a.row(i).transpose(), fit.s1(i), fit.b0(i), fit.b1(i);
    if (q == 2) p(6) = fit.b2(i);
    Eigen::MatrixXd j;
    Eigen::VectorXd r;
    linearise(readings, i, q, fit.t0_c, p, j, r);
    const Eigen::MatrixXd c = axis_covariance(j, r);
    // Where the axis' [a0 a1 a2 s1 b0 b1 (b2)] sit in fit_thermal_model's parameters: A
    // row-major, then b0, b1, (b2) and s1, each three (one per axis).
    const Eigen::Index s1_at = 12 + 3 * q + i;
    const Eigen::Index at[7] = {3 * i, 3 * i + 1, 3 * i + 2, s1_at, 9 + i, 12 + i, 15 + i};
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b < k; ++b) cov(at[a], at[b]) = c(a, b);
  }
  return cov;
}

std::string_view to_string(ThermalOrder order) {
  return order == ThermalOrder::kQuadratic ? "quadratic" : "linear";
}

std::optional<ThermalOrder> thermal_order_from_string(std::string_view text) {
  if (text == "linear") return ThermalOrder::kLinear;
  if (text == "quadratic") return ThermalOrder::kQuadratic;
  return std::nullopt;
}

}  // namespace rig::solver
