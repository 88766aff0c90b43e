#include "rig/app/fit/fits.h"

#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rig::app {

namespace {

// For a whole fit record and for a fit's head alike (a list reads heads only).
template <class Fit>
std::string reasons_text(const Fit& fit) {
  std::string out;
  for (const auto& r : fit.reasons) out += (out.empty() ? "" : "; ") + r;
  return out.empty() ? "no reason recorded" : out;
}

std::string fit_name(const db::FitRecord& fit) {
  return "fit " + std::to_string(fit.id) + " of session " + std::to_string(fit.session_id);
}

nlohmann::json optional_number(const std::optional<solver::SetSummary>& set) {
  if (!set || set->after.n == 0) return nullptr;
  return set->after.rms;
}

template <class Fit>
FitStanding standing_of(const Fit& fit) {
  const bool gates_failed = !fit.reasons.empty();
  if (fit.status == db::FitStatus::kAccepted)
    return gates_failed ? FitStanding::kGatesOverridden : FitStanding::kAccepted;
  // A rejected fit that was force-accepted and later replaced by another accepted fit goes
  // back to candidate in the store; its failed gates still make it a rejected fit.
  return gates_failed ? FitStanding::kRejected : FitStanding::kCandidate;
}

template <class Fit>
std::string standing_text_of(const Fit& fit) {
  const FitStanding standing = standing_of(fit);
  std::string out = std::string(to_string(standing));
  if (fit.accepted_by) out += " by " + *fit.accepted_by;
  if (fit.accepted_at) out += " at " + *fit.accepted_at;
  if (standing == FitStanding::kRejected || standing == FitStanding::kGatesOverridden)
    out += "; the gates' reasons: " + reasons_text(fit);
  return out;
}

}  // namespace

FitStanding fit_standing(const db::FitRecord& fit) { return standing_of(fit); }
FitStanding fit_standing(const db::FitHead& fit) { return standing_of(fit); }
std::string standing_text(const db::FitRecord& fit) { return standing_text_of(fit); }
std::string standing_text(const db::FitHead& fit) { return standing_text_of(fit); }

std::string_view to_string(FitStanding standing) {
  switch (standing) {
    case FitStanding::kCandidate:
      return "candidate";
    case FitStanding::kRejected:
      return "rejected";
    case FitStanding::kAccepted:
      return "accepted";
    case FitStanding::kGatesOverridden:
      return "accepted, quality gates overridden";
  }
  return "?";
}

db::FitRecord choose_release_fit(const db::Store& store, int64_t session_id,
                                 std::optional<int64_t> fit_id, bool force) {
  const std::string session = std::to_string(session_id);
  const std::optional<db::FitRecord> accepted =
      store.accepted_fit(session_id, db::FitReadings::kWithout);
  if (!fit_id && !accepted)
    throw std::invalid_argument(
        "session " + session + " has no accepted fit: accept one (rig fits " + session +
        " lists them; rig accept " + session + " --fit N), or name one with --fit N --force");
  db::FitRecord fit = store.fit(session_id, fit_id ? *fit_id : accepted->id);
  const FitStanding standing = fit_standing(fit);
  if (!force && (standing == FitStanding::kRejected || standing == FitStanding::kGatesOverridden))
    throw std::invalid_argument(
        fit_name(fit) + " failed its quality gates (" + reasons_text(fit) +
        (standing == FitStanding::kGatesOverridden
             ? "; accepted with them overridden by " + fit.accepted_by.value_or("?")
             : std::string()) +
        "): fit the session again, or give --force to release it "
        "anyway, marked \"quality gates overridden\"");
  if (!force && (!accepted || accepted->id != fit.id))
    throw std::invalid_argument(
        fit_name(fit) + " is not the session's accepted fit (" +
        (accepted ? "fit " + std::to_string(accepted->id) + " is" : std::string("it has none")) +
        "): accept it (rig accept " + session + " --fit " + std::to_string(fit.id) +
        "), or give --force to release it anyway");
  return fit;
}

ExportChoice choose_export_fit(const db::Store& store, int64_t session_id,
                               std::optional<int64_t> fit_id, bool force, ExportFormat format) {
  if (format != ExportFormat::kJson)
    return {Report{store.session(session_id), choose_release_fit(store, session_id, fit_id, force)},
            std::nullopt};
  ExportChoice choice{load_report(store, session_id, fit_id), std::nullopt};
  const db::FitRecord& fit = choice.report.fit;
  if (!fit_id && fit.status != db::FitStatus::kAccepted)
    choice.warning = "session " + std::to_string(session_id) +
                     " has no accepted fit: exporting its latest, fit " + std::to_string(fit.id) +
                     " (accept one with rig accept " + std::to_string(session_id) + " --fit N)";
  if (fit_standing(fit) == FitStanding::kRejected && !force)
    throw std::invalid_argument(fit_name(fit) + " was rejected: " + reasons_text(fit) +
                                "; export it anyway with --force");
  return choice;
}

db::FitRecord accept_fit(db::Store& store, int64_t session_id, int64_t fit_id,
                         const std::string& by, bool force, const std::string& reason) {
  const db::FitRecord fit = store.fit(session_id, fit_id, db::FitReadings::kWithout);
  const bool rejected = fit_standing(fit) == FitStanding::kRejected;
  if (rejected && !force)
    throw std::invalid_argument(fit_name(fit) + " was rejected: " + reasons_text(fit) +
                                "; accept it anyway with --force --reason TEXT");
  const bool blank = reason.find_first_not_of(" \t\r\n") == std::string::npos;
  if (rejected && blank)
    throw std::invalid_argument("--reason: say why " + fit_name(fit) +
                                " is accepted over its failed quality gates (" + reasons_text(fit) +
                                "); it is kept with who accepted it");
  if (by.empty()) throw std::invalid_argument("--by: who accepts must not be empty");
  // What this person saw: should someone else accept meanwhile (two reviewers on the central
  // store), theirs stands and this one is refused with db::AcceptConflict.
  const std::optional<db::FitRecord> before =
      store.accepted_fit(session_id, db::FitReadings::kWithout);
  std::optional<std::string> event;
  if (rejected)
    event = fit_name(fit) + " accepted by " + by + " over its failed quality gates (" +
            reasons_text(fit) + "), because: " + reason;
  store.accept_fit(
      session_id, fit_id, by,
      before ? db::AcceptedBefore{before->id, before->accepted_at} : db::AcceptedBefore{}, event);
  return store.fit(session_id, fit_id);
}

std::string current_user() {
  if (const char* user = std::getenv("USER"); user && *user) return user;
  if (const passwd* entry = getpwuid(getuid()); entry && entry->pw_name) return entry->pw_name;
  return "uid " + std::to_string(getuid());
}

nlohmann::json fits_json(const std::vector<db::FitRecord>& fits) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : fits) {
    const solver::FitResult& r = f.result;
    out.push_back({{"id", f.id},
                   {"model", solver::to_string(r.model)},
                   {"loss", solver::to_string(r.loss)},
                   {"created", f.created},
                   {"n_fit", r.fit_set.after.n},
                   {"n_test", r.test_set ? r.test_set->after.n : 0},
                   {"after_rms_fit_nT", r.fit_set.after.n ? nlohmann::json(r.fit_set.after.rms)
                                                          : nlohmann::json(nullptr)},
                   {"after_rms_test_nT", optional_number(r.test_set)},
                   {"after_rms_cv_nT", optional_number(r.cross_validation)},
                   {"condition_number", r.condition_number},
                   {"status", db::to_string(f.status)},
                   {"standing", to_string(fit_standing(f))},
                   {"standing_text", standing_text(f)},
                   {"reasons", f.reasons},
                   {"accepted_by", f.accepted_by ? nlohmann::json(*f.accepted_by) : nullptr},
                   {"accepted_at", f.accepted_at ? nlohmann::json(*f.accepted_at) : nullptr}});
  }
  return out;
}

}  // namespace rig::app
