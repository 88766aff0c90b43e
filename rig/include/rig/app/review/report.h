// The report model: what a fit report says, read by every renderer (text in rig/cli, JSON here,
// HTML in the web front end). Renderers format; they compute nothing (STYLE.md, 14).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <ostream>
#include <span>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "rig/app/review/uncertainty.h"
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
  // fit.result.readings was not read: the renderers visit the store's a block at a time
  // (db::Store::visit_fit_readings; issue 25), the memory of a block, not of the fit.
  bool readings_in_store = false;
  // Each parameter's predicted beside its achieved standard error (issue 27): set wherever a
  // report is made for a person (load_report, fit_and_store, fit_preview, a run's fit).
  std::optional<UncertaintyCheck> uncertainty{};
};

// The session's given fit, else its accepted fit, else its latest (with the newer fit beside
// an accepted one). With db::FitReadings::kWithout, the fit's per-reading results are left in
// the store (Report::readings_in_store), for a renderer given the store. Throws db::NotFound.
Report load_report(const db::Store& store, int64_t session_id,
                   std::optional<int64_t> fit_id = std::nullopt,
                   db::FitReadings readings = db::FitReadings::kWith);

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
// the head through nlohmann and the result's "readings" written directly, element by element,
// in the bytes nlohmann would dump (issue 25): the memory of a block of readings, not of a DOM
// of the session, and the same bytes. Returns false when the sink refused a piece (nothing more is
// written). Between blocks of readings, throws Cancelled when `stop` was asked for
// (common/cancel.h).
bool write_report_json(const Report& report, const TextSink& sink, std::stop_token stop = {});
void write_report_json(const Report& report, std::ostream& out, std::stop_token stop = {});
// The same for a report whose readings are in the store (Report::readings_in_store): visited
// there a block at a time, each evaluated again as when a fit is read (issue 25).
bool write_report_json(const Report& report, const db::Store& store, const TextSink& sink,
                       std::stop_token stop = {});
void write_report_json(const Report& report, const db::Store& store, std::ostream& out,
                       std::stop_token stop = {});

// The report's per-reading results a block at a time, in the fit's order, with the pairs
// they were evaluated on when the store gives them (empty otherwise): from memory, or from
// `store` when the report left them there (it must be given then: std::logic_error). `visit`
// returns false to end the visit there. Throws Cancelled between blocks once `stop` is
// requested.
using ReadingsVisit =
    std::function<bool(std::size_t first, std::span<const solver::ReadingResult> readings,
                       std::span<const solver::ReadingPair> pairs)>;
void visit_report_readings(const Report& report, const db::Store* store,
                           const std::stop_token& stop, const ReadingsVisit& visit);

}  // namespace rig::app
