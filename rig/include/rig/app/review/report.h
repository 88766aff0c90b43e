// The report model: what a fit report says, read by every renderer (text in rig/cli, JSON here,
// HTML in the web front end). Renderers format; they compute nothing (STYLE.md, 14).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <ostream>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "rig/db/store.h"

namespace rig::app {

enum class FitStanding;  // fits.h: candidate, rejected, accepted, gates overridden

// A fit as a list or a summary names it: what it is, how good, and how it stands (fits.h).
struct FitBrief {
  int64_t id = 0;
  std::string model;
  std::optional<double> after_rms_nT;  // its fit set's; none for an orthogonality fit (no F^)
  FitStanding standing{};              // fit_standing(fit)
  std::string standing_text;           // standing_text(fit): with who, when and the reasons
  std::vector<std::string> reasons;    // the quality gates' (empty when they passed)
};
FitBrief fit_brief(const db::FitHead& fit);  // from its row's columns (db::Store::fit_heads)
// "fit 3, after RMS 12.3 nT, candidate" (the standing in full: who, when, the gates' reasons).
std::string fit_brief_text(const FitBrief& fit);

// Which fit is "the" fit of a session: the accepted one, else the latest (then a candidate or
// a rejected fit, as its standing says); and the latest beside it when that is newer than the
// accepted one, for whoever should know a newer fit is waiting (issue 23).
struct SessionFits {
  std::optional<FitBrief> fit;              // none: the session has no fit
  std::optional<FitBrief> newer_candidate;  // a fit newer than the accepted one
};
// From the store's fit heads (one query: a page of sessions never parses a stored result).
SessionFits session_fits(const db::Store& store, const db::SessionRecord& session);

struct Report {
  db::SessionRecord session;
  db::FitRecord fit;
  // When the fit shown is the accepted one by default: a newer fit, not accepted.
  std::optional<FitBrief> newer_candidate{};
};

// The session's given fit, else its accepted fit, else its latest (with the newer fit beside
// an accepted one). Throws db::NotFound.
Report load_report(const db::Store& store, int64_t session_id,
                   std::optional<int64_t> fit_id = std::nullopt);

// The JSON renderer: {"session", "fit" (null when not stored), "status", "standing",
// "standing_text", "reasons", "accepted_by", "accepted_at", "newer_candidate" (null, or
// {"id", "model", "after_rms_nT", "standing", "standing_text"}), "created", "options",
// "result"}.
nlohmann::json report_json(const Report& report);
// The same without the result's "readings" (the head a streamed report is written around).
nlohmann::json report_json(const Report& report, bool with_readings);
nlohmann::json fit_brief_json(const std::optional<FitBrief>& fit);

// Where streamed text goes, piece by piece: false when its reader went away (a web client
// gone), and the writer stops.
using TextSink = std::function<bool(std::string_view)>;

// report_json(report) as text, as the command line prints a document (dump(2) and a newline),
// the head through nlohmann and the result's "readings" element by element (issue 25): the
// memory of a block of readings, not of a DOM of the session, and the same document when
// parsed. Returns false when the sink refused a piece (nothing more is written). Between blocks
// of readings, throws Cancelled when `stop` was asked for (common/cancel.h).
bool write_report_json(const Report& report, const TextSink& sink, std::stop_token stop = {});
void write_report_json(const Report& report, std::ostream& out, std::stop_token stop = {});

}  // namespace rig::app
