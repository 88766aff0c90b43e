// Managing a session's fits (issue 12): listing them, accepting one, and choosing the one that
// goes out. The accepted fit is what export takes; a rejected one never goes out by accident.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/app/export/export_formats.h"
#include "rig/app/review/report.h"
#include "rig/db/store.h"

namespace rig::app {

struct ExportChoice {
  Report report;
  std::optional<std::string> warning;  // e.g. no accepted fit: the latest was taken
};

// How a fit stands for whoever receives it (an export, a report, the certificate, a page).
// A fit whose quality gates failed keeps its reasons when someone accepts it with --force:
// it is then accepted with its gates overridden, and says so wherever it goes.
enum class FitStanding { kCandidate, kRejected, kAccepted, kGatesOverridden };
FitStanding fit_standing(const db::FitRecord& fit);
FitStanding fit_standing(const db::FitHead& fit);
// "candidate", "rejected", "accepted", "accepted, quality gates overridden".
std::string_view to_string(FitStanding standing);
// One line for a person: the standing, who accepted and when, and the gates' reasons.
std::string standing_text(const db::FitRecord& fit);
std::string standing_text(const db::FitHead& fit);

// The fit that leaves the rig for a vehicle or a certificate's reader (every firmware format
// and the certificate; one rule, issue 23): the session's accepted fit. Any other fit (given as
// `fit_id`), and any fit that failed a quality gate (rejected, or accepted with its gates
// overridden), goes out only with `force`, and then says so. Refusals are std::invalid_argument
// saying what to do; db::NotFound for an unknown session or fit.
db::FitRecord choose_release_fit(const db::Store& store, int64_t session_id,
                                 std::optional<int64_t> fit_id, bool force);

// The fit to export in `format`. A firmware format (csv, c-header, ardupilot, px4) takes
// choose_release_fit's. JSON is a review format: `fit_id` when given, else the accepted fit,
// else the latest with a warning; only a rejected fit needs `force` there.
ExportChoice choose_export_fit(const db::Store& store, int64_t session_id,
                               std::optional<int64_t> fit_id, bool force, ExportFormat format);

// Makes `fit_id` the session's accepted fit, by `by` (`rig accept`, and the review page's
// accept). A rejected fit is refused with std::invalid_argument (its reasons) unless `force`,
// and forced only with a `reason`: why it is released despite its gates, kept in the session's
// events with who accepted it and the gates' reasons, in the acceptance's transaction (issue
// 26). Returns the fit as accepted.
db::FitRecord accept_fit(db::Store& store, int64_t session_id, int64_t fit_id,
                         const std::string& by, bool force, const std::string& reason = {});

// Who accepts when nobody says: the login name ($USER, else the password entry, else "uid N").
std::string current_user();

// `rig fits --json`: one object per fit with id, model, loss, created, n fit/test, after RMS
// (fit, test, cross-validated), condition number, status, standing and standing_text,
// reasons, accepted by and at.
nlohmann::json fits_json(const std::vector<db::FitRecord>& fits);

}  // namespace rig::app
