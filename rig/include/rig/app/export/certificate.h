// The calibration certificate (`rig certificate`): one printable page for the accepted fit of a
// session, in the spirit of an ISO/IEC 17025 certificate (docs/certificate.md). The model is
// computed here, from the store; render_certificate_html() only formats it (STYLE.md, 14).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/review/uncertainty.h"
#include "rig/db/store.h"

namespace rig::app {

inline constexpr double kCoverageFactor = 2.0;  // k of every expanded uncertainty U = k u

struct CertificateParameter {
  std::string name;  // M11..M33, b1..b3: the deployed correction F^ = M (Fm - b)
  double value = 0;
  double expanded_uncertainty = 0;  // U = k u, k = 2
  std::string unit;                 // "" (M) or "nT" (b)
};

// The corrected total-field error e = |M (Fm - b)| - |F| over one set of readings.
struct CertificateResult {
  std::string set;  // "fit" or "test (held out)"
  int n = 0;
  double before_rms_nT = 0;
  double after_rms_nT = 0;
  double after_rms_U_nT = 0;  // U of after_rms, from the parameter covariance
  double after_max_abs_nT = 0;
  double field_U_max_nT = 0;  // largest U of a corrected total |F^| over the set's readings
};

// A fit that failed a quality gate, issued with --force: the heading's "quality gates
// overridden" stamp. `by`, `at`: who accepted it with its gates overridden, and when; for a fit
// issued without being accepted, whoever issued the certificate, at its issue.
struct CertificateOverride {
  std::vector<std::string> reasons;
  std::string by, at;
};

struct Certificate {
  std::string number;  // "RIG-<session>-<fit>"
  std::string issued;  // UTC ISO-8601 of rendering
  std::string software_version;
  std::string sensor, operator_name, accepted_by, accepted_at;  // "not recorded" when missing
  int64_t session_id = 0;
  int64_t fit_id = 0;
  std::string session_created, session_source, fit_created, model, loss;
  std::string rig_profile, profile_sha256, procedure;  // "not recorded" (an import) when absent
  std::string lab_field;  // e.g. "|B| = 49 873.2 nT, U = 12.4 nT (k = 2), from ..."
  // A fit across temperature (issue 31): the range over which the calibration holds (the points
  // fitted), the model's order, T0 (the correction above is at T0) and the tempcos with their U.
  std::optional<std::string> temperature;
  // The drift correction applied (issue 28: drift_statement), and the reference's own noise as
  // a term of the budget, U = k correction_sigma_nT, in the offsets' and results' U already.
  std::string drift;
  std::optional<double> drift_U_nT;
  bool composed = false;  // the sensor's own calibration is part of the correction
  std::vector<CertificateParameter> correction;
  std::vector<CertificateResult> results;
  std::string standing;  // to_string(fit_standing(fit)) (fits.h); the stamp has the reasons
  std::optional<CertificateOverride> gates_overridden;
  // Set when the fit is not the session's accepted one (issued with --force): who issued it.
  std::optional<std::string> not_accepted_issued_by;
  // Each parameter's predicted beside its achieved standard error, and the 2x flag (issue 27).
  std::optional<UncertaintyCheck> uncertainty;
};

// Which fit, as `rig certificate --fit N --force` says (choose_release_fit's rule, fits.h).
struct CertificateChoice {
  std::optional<int64_t> fit;
  bool force = false;
};

// The certificate of the fit choose_release_fit gives (the accepted one; another, or one that
// failed a quality gate, only with `choice.force`, and then stamped so). Throws
// std::invalid_argument for a fit refused by that rule, one without a correction
// (orthogonality) or without a parameter covariance (stored before rig kept it: fit again and
// accept the new fit), and db::NotFound for an unknown session or fit.
Certificate make_certificate(const db::Store& store, int64_t session_id,
                             const std::string& software_version,
                             const CertificateChoice& choice = {});

// One self-contained A4 page: inline CSS, no script, no image.
std::string render_certificate_html(const Certificate& certificate);

}  // namespace rig::app
