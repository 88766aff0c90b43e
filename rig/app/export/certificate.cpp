// The certificate's model: the accepted fit's deployed correction with the expanded
// uncertainty of each parameter, and the corrected total-field error with its uncertainty, both
// propagated from the fit's parameter covariance by first-order (delta method) Jacobians.
#include "rig/app/export/certificate.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>

#include "common/digest.h"
#include "export/certificate_drift.h"
#include "export/thermal_export.h"
#include "rig/app/fit/fits.h"
#include "rig/drivers/profile.h"
#include "rig/procedures/procedure.h"

namespace rig::app {

namespace {

using solver::Mat3;
using solver::Vec3;
constexpr const char* kCertNotRecorded = "not recorded";

std::string cert_or_not_recorded(const std::optional<std::string>& value) {
  return value && !value->empty() ? *value : kCertNotRecorded;
}

std::string cert_number(double value, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

struct CertCorrection {
  Mat3 M;
  Vec3 b;
};

// The deployed correction as a function of the fit's parameters, in their order. The affine
// path's parameters are A and b (M = A^-1); the scalar model's are M's upper triangle and b.
// A composed correction M = M_s A^-1, b = b_c + A b_s (fit.h, Composition) takes the sensor's
// own calibration (M_s, b_s) as exact: the fit keeps no covariance of that stage.
std::function<CertCorrection(const Eigen::VectorXd&)> cert_correction_map(
    const solver::FitResult& r) {
  std::vector<std::pair<char, std::pair<int, int>>> slots;  // 'A' / 'M' / 'b', row, column
  for (const auto& p : r.parameters) {
    const char kind = p.name.empty() ? '?' : p.name[0];
    if ((kind == 'A' || kind == 'M') && p.name.size() == 3)
      slots.push_back({kind, {p.name[1] - '1', p.name[2] - '1'}});
    else if (kind == 'b' && p.name.size() == 2)
      slots.push_back({kind, {p.name[1] - '1', 0}});
    else if (r.thermal && (kind == 's' || kind == 'b'))  // a tempco: M and b at T0 do not move
      slots.push_back({'-', {0, 0}});
    else
      throw std::invalid_argument("certificate: parameter '" + p.name + "' is not of a correction");
  }
  const bool affine = !slots.empty() && slots.front().first == 'A';
  // (A thermal fit's M and b are at T0; certificate_temperature_text states its tempcos.)
  return [r, slots, affine](const Eigen::VectorXd& theta) {
    Mat3 A = r.A;
    Mat3 M = affine ? Mat3(r.A.inverse()) : r.M;
    Vec3 b = r.b;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const auto [kind, at] = slots[i];
      const double v = theta(static_cast<Eigen::Index>(i));
      if (kind == 'A') A(at.first, at.second) = v;
      if (kind == 'M') M(at.first, at.second) = v;
      if (kind == 'b') b(at.first) = v;
    }
    if (affine) M = A.inverse();
    if (r.composition)
      return CertCorrection{r.composition->sensor_M * M, b + A * r.composition->sensor_b};
    return CertCorrection{M, b};
  };
}

// Central differences of f at theta, one column per parameter, with steps of a thousandth of
// each parameter's standard error (the scale on which the covariance says anything).
Eigen::MatrixXd cert_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                              const Eigen::VectorXd& theta, const Eigen::VectorXd& sigma) {
  const Eigen::VectorXd f0 = f(theta);
  Eigen::MatrixXd J(f0.size(), theta.size());
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    const double h = sigma(k) > 0 ? 1e-3 * sigma(k) : 1e-9 * std::max(1.0, std::abs(theta(k)));
    Eigen::VectorXd up = theta, down = theta;
    up(k) += h;
    down(k) -= h;
    J.col(k) = (f(up) - f(down)) / (2 * h);
  }
  return J;
}

Eigen::VectorXd cert_flatten(const CertCorrection& c) {
  Eigen::VectorXd v(12);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v(3 * i + j) = c.M(i, j);
  v.tail<3>() = c.b;
  return v;
}

double cert_rms(const Eigen::VectorXd& e) {
  return e.size() ? std::sqrt(e.squaredNorm() / e.size()) : 0;
}

std::string cert_lab_field_text(const solver::FitOptions& options, const solver::FitResult& r,
                                const std::vector<solver::ReadingPair>& pairs) {
  const auto stated = [](const solver::LabField& f) {
    const double total = f.field_nT.norm();
    // u(|B|) to first order: the per-axis standard errors projected on B's direction.
    const double u = total > 0 ? f.field_nT.cwiseProduct(f.std_error_nT).norm() / total : 0;
    const std::string uncertainty =
        u > 0 ? "U = " + cert_number(kCoverageFactor * u, 1) + " nT (k = 2)"
              : "stated without an uncertainty";
    return "|B| = " + cert_number(total, 1) + " nT, " + uncertainty + ", from " +
           (f.source.empty() ? std::string(kCertNotRecorded) : f.source);
  };
  if (options.lab_field) return stated(*options.lab_field);
  if (r.lab_field_estimate) return stated(r.lab_field_estimate->lab_field);
  if (pairs.size() < 2) return kCertNotRecorded;
  Eigen::VectorXd totals(static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i)
    totals(static_cast<Eigen::Index>(i)) = pairs[i].reference_total_nT;
  const double mean = totals.mean();
  const double sd = std::sqrt((totals.array() - mean).square().sum() / (totals.size() - 1));
  return "|F| = " + cert_number(mean, 1) + " nT (mean of the " + std::to_string(totals.size()) +
         " reference readings without the carrier), U = " + cert_number(kCoverageFactor * sd, 1) +
         " nT (k = 2, from their standard deviation: the reference's variation over the attitudes)";
}

// The corrected total-field error over one set, e_i(theta) = |M (Fm_i - b)| - T_i, with its
// uncertainty. T_i is the reference |F_i|, or |B_lab| for a composed correction (which
// corrects to the true field: fit.h, Composition) and for the attitude model (whose reference
// is the lab field). Empty where the pairs' carrier readings are not what the fit was
// evaluated on (an attitude fit of another phase): the errors must be the stored ones (per
// reading; a composed fit, its "composed" stage RMS) to roundoff.
std::optional<CertificateResult> cert_set_result(
    const solver::FitResult& r, const solver::FitOptions& options, solver::ReadingSet set,
    const std::vector<const solver::ReadingPair*>& chosen, const std::vector<double>& afters,
    const std::function<CertCorrection(const Eigen::VectorXd&)>& map, const Eigen::VectorXd& theta,
    const Eigen::VectorXd& sigma) {
  if (chosen.empty()) return std::nullopt;
  const bool composed = r.composition.has_value();
  // Against the lab field: a composed correction, and the attitude model's references.
  const bool against_lab = composed || r.model == solver::Model::kAttitude;
  if (against_lab && !options.lab_field) return std::nullopt;
  const auto m = static_cast<Eigen::Index>(chosen.size());
  Eigen::VectorXd truth(m), before(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& p = *chosen[static_cast<std::size_t>(i)];
    truth(i) = against_lab ? options.lab_field->field_nT.norm() : p.reference_total_nT;
    before(i) = p.measured_nT.norm() - truth(i);
  }
  const auto errors = [&](const Eigen::VectorXd& t) {
    const CertCorrection d = map(t);
    Eigen::VectorXd e(m);
    for (Eigen::Index i = 0; i < m; ++i)
      e(i) = (d.M * (chosen[static_cast<std::size_t>(i)]->measured_nT - d.b)).norm() - truth(i);
    return e;
  };
  const Eigen::VectorXd e = errors(theta);
  const auto same = [](double a, double b) { return std::abs(a - b) < 1e-6 * (1 + std::abs(b)); };
  if (composed) {
    bool found = false;
    for (const auto& stage : r.composition->stages) {
      if (stage.name != "composed") continue;
      const solver::ErrorStats& stats = set == solver::ReadingSet::kFit ? stage.fit : stage.test;
      found = stats.n == static_cast<int>(m) && same(cert_rms(e), stats.rms);
    }
    if (!found) return std::nullopt;
  } else {
    for (Eigen::Index i = 0; i < m; ++i)
      if (!same(e(i), afters[static_cast<std::size_t>(i)])) return std::nullopt;
  }
  const Eigen::MatrixXd& cov = *r.covariance;
  const Eigen::MatrixXd Je = cert_jacobian(errors, theta, sigma);
  const Eigen::VectorXd field_u = (Je * cov * Je.transpose()).diagonal().cwiseMax(0).cwiseSqrt();
  const auto rms_of = [&](const Eigen::VectorXd& t) {
    return Eigen::VectorXd::Constant(1, cert_rms(errors(t)));
  };
  const Eigen::MatrixXd Jr = cert_jacobian(rms_of, theta, sigma);
  CertificateResult result;
  result.set = set == solver::ReadingSet::kFit ? "fit" : "test (held out)";
  result.n = static_cast<int>(m);
  result.before_rms_nT = cert_rms(before);
  result.after_rms_nT = cert_rms(e);
  result.after_rms_U_nT =
      kCoverageFactor * std::sqrt(std::max(0.0, (Jr * cov * Jr.transpose())(0, 0)));
  result.after_max_abs_nT = e.cwiseAbs().maxCoeff();
  result.field_U_max_nT = kCoverageFactor * field_u.maxCoeff();
  return result;
}

}  // namespace

Certificate make_certificate(const db::Store& store, int64_t session_id,
                             const std::string& software_version, const CertificateChoice& choice) {
  const db::SessionRecord session = store.session(session_id);
  const db::FitRecord fit = choose_release_fit(store, session_id, choice.fit, choice.force);
  const solver::FitResult& r = fit.result;
  const std::string name =
      "fit " + std::to_string(fit.id) + " of session " + std::to_string(session_id);
  if (r.model == solver::Model::kOrthogonality)
    throw std::invalid_argument(name + " is an orthogonality fit: it has no correction to certify");
  if (!r.covariance)
    throw std::invalid_argument(name +
                                " has no parameter covariance (it was stored before rig "
                                "kept it): fit the session again and accept the new fit");

  Certificate c;
  c.number = "RIG-" + std::to_string(session_id) + "-" + std::to_string(fit.id);
  c.issued = db::utc_now_iso8601();
  c.software_version = software_version;
  c.sensor = cert_or_not_recorded(session.sensor);
  c.operator_name = cert_or_not_recorded(session.operator_name);
  c.accepted_by = cert_or_not_recorded(fit.accepted_by);
  c.accepted_at = cert_or_not_recorded(fit.accepted_at);
  c.session_id = session_id;
  c.fit_id = fit.id;
  c.session_created = session.created;
  c.session_source = session.source;
  c.fit_created = fit.created;
  const FitStanding standing = fit_standing(fit);
  c.standing = std::string(to_string(standing));
  if (standing == FitStanding::kGatesOverridden)
    c.gates_overridden = CertificateOverride{fit.reasons, c.accepted_by, c.accepted_at};
  else if (standing == FitStanding::kRejected)
    c.gates_overridden = CertificateOverride{fit.reasons, current_user(), c.issued};
  if (fit.status != db::FitStatus::kAccepted) c.not_accepted_issued_by = current_user();
  c.model = std::string(solver::to_string(r.model));
  c.loss = std::string(solver::to_string(r.loss));
  c.composed = r.composition.has_value();
  c.rig_profile = kCertNotRecorded;
  c.profile_sha256 = kCertNotRecorded;
  c.procedure = kCertNotRecorded;
  if (session.rig_profile) {
    c.profile_sha256 = sha256_hex(*session.rig_profile);
    try {
      c.rig_profile = drivers::parse_profile(*session.rig_profile, "stored profile").name;
    } catch (const std::exception&) {
      c.rig_profile = "(the stored text does not parse)";
    }
  }
  if (session.procedure) {
    try {
      c.procedure = procedures::parse_procedure(*session.procedure, "stored procedure").name;
    } catch (const std::exception&) {
      c.procedure = "(the stored text does not parse)";
    }
  }

  const auto n = static_cast<Eigen::Index>(r.parameters.size());
  Eigen::VectorXd theta(n), sigma(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    theta(k) = r.parameters[static_cast<std::size_t>(k)].value;
    sigma(k) = r.parameters[static_cast<std::size_t>(k)].std_error;
  }
  const Eigen::MatrixXd& cov = *r.covariance;
  const auto map = cert_correction_map(r);
  const auto deployed = [&](const Eigen::VectorXd& t) { return cert_flatten(map(t)); };
  const Eigen::MatrixXd J = cert_jacobian(deployed, theta, sigma);
  const Eigen::VectorXd value = deployed(theta);
  const Eigen::VectorXd u = (J * cov * J.transpose()).diagonal().cwiseMax(0).cwiseSqrt();
  for (int k = 0; k < 12; ++k) {
    const std::string pname = k < 9 ? "M" + std::to_string(k / 3 + 1) + std::to_string(k % 3 + 1)
                                    : "b" + std::to_string(k - 8);
    c.correction.push_back({pname, value(k), kCoverageFactor * u(k), k < 9 ? "" : "nT"});
  }

  // The readings the fit was made from, by label, with the set the fit gave them.
  const std::vector<solver::ReadingPair> pairs = store.reading_pairs(session_id);
  c.lab_field = cert_lab_field_text(fit.options, r, pairs);
  if (r.thermal) c.temperature = internal::certificate_temperature_text(*r.thermal);
  std::map<std::string, const solver::ReadingPair*> by_label;
  for (const auto& p : pairs) by_label[p.label] = &p;
  for (const solver::ReadingSet set : {solver::ReadingSet::kFit, solver::ReadingSet::kTest}) {
    std::vector<const solver::ReadingPair*> chosen;
    std::vector<double> afters;
    for (const auto& reading : r.readings) {
      const auto found = by_label.find(reading.label);
      if (reading.set != set || found == by_label.end()) continue;
      chosen.push_back(found->second);
      afters.push_back(reading.after_nT);
    }
    if (auto result = cert_set_result(r, fit.options, set, chosen, afters, map, theta, sigma))
      c.results.push_back(*result);
  }
  c.uncertainty = check_uncertainty(store, session, fit);
  internal::add_drift_term(r, c);
  return c;
}

}  // namespace rig::app
