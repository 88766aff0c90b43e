// The store's fits (store.cpp): adding one (compactly when its readings can be made again),
// reading, accepting, listing.
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "rig/db/fit_json.h"
#include "rig/db/label_rule.h"
#include "rig/db/store.h"
#include "rig/solver/huge_pages.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {
namespace {

using solver::Vec3;

constexpr const char* kFitColumns =
    "id, session_id, created, options, result, status, reasons, accepted_by, accepted_at, "
    "cv_after FROM fits ";

// Readings a visit of a fit's results gives at once: a stored block of an import.
constexpr std::size_t kReadingsPerVisit = 1024;

// A fit the store can keep without its per-reading results: one of solver::fit() (affine or
// scalar, F^ = M (Fm - b) on every pair) made from the pairs `source` names.
bool compactable(const solver::FitResult& r, const std::optional<PairSource>& source) {
  using solver::Model;
  return source && source->count == r.readings.size() &&
         (r.model == Model::kAffine || r.model == Model::kScalar) && !r.attitude &&
         !r.orthogonality;
}

// The cross-validated errors as little-endian doubles, NaN where a reading has none; empty
// when no reading has one.
std::vector<std::byte> cv_after_bytes(const solver::FitResult& r) {
  const bool any = std::any_of(r.readings.begin(), r.readings.end(),
                               [](const auto& x) { return x.cv_after_nT.has_value(); });
  std::vector<std::byte> bytes;
  if (!any) return bytes;
  bytes.reserve(8 * r.readings.size());
  for (const auto& x : r.readings) {
    const auto bits = std::bit_cast<uint64_t>(x.cv_after_nT.value_or(std::nan("")));
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::byte>((bits >> (8 * i)) & 0xff));
  }
  return bytes;
}

double cv_after_at(std::span<const std::byte> bytes, std::size_t i) {
  uint64_t bits = 0;
  for (int k = 0; k < 8; ++k)
    bits |= static_cast<uint64_t>(std::to_integer<unsigned>(bytes[8 * i + k])) << (8 * k);
  return std::bit_cast<double>(bits);
}

nlohmann::json source_json(const PairSource& source) {
  return {{"include_unstable", source.include_unstable},
          {"last_carrier_step", source.last_carrier_step},
          {"count", source.count}};
}

PairSource source_from_json(const nlohmann::json& j) {
  return {j.at("include_unstable").get<bool>(), j.at("last_carrier_step").get<int64_t>(),
          j.at("count").get<std::size_t>()};
}

FitStatus fit_status_from_string(const std::string& text) {
  if (text == "candidate") return FitStatus::kCandidate;
  if (text == "accepted") return FitStatus::kAccepted;
  if (text == "rejected") return FitStatus::kRejected;
  throw Error("unknown fit status '" + text + "' in the database", SQLITE_CORRUPT);
}

}  // namespace

std::string_view to_string(FitStatus status) {
  switch (status) {
    case FitStatus::kCandidate:
      return "candidate";
    case FitStatus::kAccepted:
      return "accepted";
    case FitStatus::kRejected:
      return "rejected";
  }
  return "unknown";
}

FitRecord Store::read_fit(const Statement& s, FitReadings readings,
                          std::optional<PairSource>* pair_source) const {
  FitRecord r;
  r.id = s.get_int(0);
  r.session_id = s.get_int(1);
  r.created = s.get_text(2);
  std::optional<PairSource> source;
  try {
    r.options = fit_options_from_json(nlohmann::json::parse(s.get_text(3)));
    const nlohmann::json result = nlohmann::json::parse(s.get_text(4));
    r.result = fit_result_from_json(result);
    if (result.contains("readings_from")) source = source_from_json(result.at("readings_from"));
    r.reasons = nlohmann::json::parse(s.get_text(6)).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error("fit " + std::to_string(r.id) + ": stored JSON does not parse: " + e.what(),
                SQLITE_MISMATCH);
  } catch (const Error& e) {
    throw Error("fit " + std::to_string(r.id) + ": " + e.what(), e.code());
  }
  r.status = fit_status_from_string(s.get_text(5));
  if (!s.is_null(7)) r.accepted_by = s.get_text(7);
  if (!s.is_null(8)) r.accepted_at = s.get_text(8);
  if (source && readings == FitReadings::kWith) make_readings_again(*source, s.get_blob(9), &r);
  if (pair_source) *pair_source = source;
  return r;
}

namespace {

std::string fit_name(int64_t fit_id, int64_t session_id) {
  return "fit " + std::to_string(fit_id) + " of session " + std::to_string(session_id);
}

void check_pair_count(const std::string& which, std::size_t made_from, std::size_t now) {
  if (now != made_from) {
    throw Error(which + " was made from " + std::to_string(made_from) +
                    " reading pairs, and the session now has " + std::to_string(now) +
                    " up to the same step: its readings changed after the fit",
                SQLITE_CORRUPT);
  }
}

void check_cv_after(const std::string& which, std::span<const std::byte> cv_after,
                    std::size_t count) {
  if (!cv_after.empty() && cv_after.size() != 8 * count) {
    throw Error(which + ": its cross-validated errors are " + std::to_string(cv_after.size()) +
                    " bytes for " + std::to_string(count) + " readings",
                SQLITE_CORRUPT);
  }
}

// What solver::evaluate cannot know of readings `first` ..: their outlier flags (by label) and
// their cross-validated errors.
void mark_readings(std::span<solver::ReadingResult> readings, std::size_t first,
                   const std::unordered_set<std::string>& outliers,
                   std::span<const std::byte> cv_after) {
  for (std::size_t i = 0; i < readings.size(); ++i) {
    solver::ReadingResult& reading = readings[i];
    // Not hashed when there are none: a fit of 10^6 readings read for a page (issue 25).
    reading.outlier = !outliers.empty() && outliers.contains(reading.label);
    if (cv_after.empty()) continue;
    const double cv = cv_after_at(cv_after, first + i);
    if (!std::isnan(cv)) reading.cv_after_nT = cv;
  }
}

}  // namespace

// The per-reading results of a fit stored without them: evaluated again on the pairs it was
// made from (solver::evaluate: the same numbers), with its outlier flags and its
// cross-validated errors.
void Store::make_readings_again(const PairSource& source, std::span<const std::byte> cv_after,
                                FitRecord* fit) const {
  const std::string which = fit_name(fit->id, fit->session_id);
  const auto pairs =
      pairs_up_to(fit->session_id, source.include_unstable, source.last_carrier_step, nullptr);
  check_pair_count(which, source.count, pairs.size());
  check_cv_after(which, cv_after, pairs.size());
  solver::FitResult& result = fit->result;
  result.readings = solver::evaluate(pairs, result.M, result.b);
  const std::unordered_set<std::string> outliers(result.outliers.begin(), result.outliers.end());
  mark_readings(result.readings, 0, outliers, cv_after);
}

void Store::visit_fit_readings(int64_t session_id, int64_t fit_id,
                               const FitReadingsVisit& visit) const {
  require_session(session_id);
  auto query_use =
      db_.cached(std::string("SELECT ") + kFitColumns + "WHERE session_id = ? AND id = ?");
  Statement& query = *query_use;
  query.bind(1, session_id).bind(2, fit_id);
  if (!query.step())
    throw NotFound("no fit " + std::to_string(fit_id) + " of session " +
                   std::to_string(session_id) + " in " + db_.path().string());
  std::optional<PairSource> source;
  const FitRecord fit = read_fit(query, FitReadings::kWithout, &source);
  const auto& stored = fit.result.readings;
  if (!source) {  // stored with its results
    for (std::size_t first = 0; first < stored.size(); first += kReadingsPerVisit) {
      const std::size_t n = std::min(kReadingsPerVisit, stored.size() - first);
      if (!visit(first, std::span(stored).subspan(first, n), {})) return;
    }
    return;
  }
  const std::string which = fit_name(fit_id, session_id);
  const std::span<const std::byte> cv_after = query.get_blob(9);  // the row stays current
  check_cv_after(which, cv_after, source->count);
  const std::unordered_set<std::string> outliers(fit.result.outliers.begin(),
                                                 fit.result.outliers.end());
  std::vector<solver::ReadingPair> pairs;
  std::size_t seen = 0;
  bool stopped = false;
  visit_pairs_up_to(session_id, source->include_unstable, source->last_carrier_step,
                    kReadingsPerVisit, &pairs, [&](std::size_t first) {
                      seen = first + pairs.size();
                      if (seen > source->count) check_pair_count(which, source->count, seen);
                      std::vector<solver::ReadingResult> readings =
                          solver::evaluate(pairs, fit.result.M, fit.result.b);
                      mark_readings(readings, first, outliers, cv_after);
                      stopped = !visit(first, readings, pairs);
                      pairs.clear();
                      return !stopped;
                    });
  if (!stopped) check_pair_count(which, source->count, seen);
}

int64_t Store::add_fit(int64_t session_id, const solver::FitOptions& options,
                       const solver::FitResult& result, const FitVerdict& verdict,
                       const std::optional<PairSource>& source) {
  if (verdict.status == FitStatus::kAccepted)
    throw std::invalid_argument("a fit is accepted with Store::accept_fit, not when it is added");
  WriteScope scope(db_);
  require_session(session_id);
  const bool compact = compactable(result, source);
  nlohmann::json whole = to_json(result, !compact);
  if (compact) whole["readings_from"] = source_json(*source);
  const nlohmann::json statistics = {
      {"fit_set", whole.at("fit_set")},
      {"test_set", whole.at("test_set")},
      {"cross_validation", whole.at("cross_validation")},
      {"cross_validation_method", whole.at("cross_validation_method")}};
  auto insert_use = db_.cached(
      "INSERT INTO fits (session_id, created, model, loss, options, parameters, "
      "statistics, summary, result, after_rms_nt, status, reasons, cv_after) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, session_id)
      .bind(2, utc_now_iso8601())
      .bind(3, to_string(result.model))
      .bind(4, to_string(result.loss))
      .bind(5, to_json(options).dump())
      .bind(6, whole.at("parameters").dump())
      .bind(7, statistics.dump())
      .bind(8, whole.at("summary").dump())
      .bind(9, whole.dump())
      .bind(10, result.fit_set.after.rms)
      .bind(11, to_string(verdict.status))
      .bind(12, nlohmann::json(verdict.reasons).dump());
  const std::vector<std::byte> cv_after =
      compact ? cv_after_bytes(result) : std::vector<std::byte>{};
  if (cv_after.empty()) {
    insert.bind_null(13);
  } else {
    insert.bind_blob(13, cv_after);
  }
  insert.step();
  const int64_t id = insert.get_int(0);
  insert.reset();
  scope.commit();
  return id;
}

FitRecord Store::fit(int64_t session_id, std::optional<int64_t> fit_id,
                     FitReadings readings) const {
  require_session(session_id);
  auto query_use =
      db_.cached(fit_id ? std::string("SELECT ") + kFitColumns + "WHERE session_id = ? AND id = ?"
                        : std::string("SELECT ") + kFitColumns +
                              "WHERE session_id = ? ORDER BY id DESC LIMIT 1");
  Statement& query = *query_use;
  query.bind(1, session_id);
  if (fit_id) query.bind(2, *fit_id);
  if (!query.step()) {
    const std::string where = " in " + db_.path().string();
    throw NotFound(fit_id ? "no fit " + std::to_string(*fit_id) + " of session " +
                                std::to_string(session_id) + where
                          : "session " + std::to_string(session_id) + " has no fits" + where);
  }
  return read_fit(query, readings);
}

void Store::accept_fit(int64_t session_id, int64_t fit_id, const std::string& by,
                       std::optional<AcceptedBefore> seen,
                       const std::optional<std::string>& event) {
  WriteScope scope(db_);
  if (db_.backend() == Backend::kPostgres) {
    // Two accepts of one session wait for each other here; the second then sees the first.
    auto lock_use = db_.cached("SELECT id FROM sessions WHERE id = ? FOR UPDATE");
    lock_use->bind(1, session_id);
    lock_use->step();
  }
  fit(session_id, fit_id, FitReadings::kWithout);  // NotFound names the fit and the session
  if (seen) {
    const std::optional<FitRecord> now = accepted_fit(session_id, FitReadings::kWithout);
    const std::optional<int64_t> now_id = now ? std::optional(now->id) : std::nullopt;
    const std::optional<std::string> now_at = now ? now->accepted_at : std::nullopt;
    if (now_id != seen->fit || now_at != seen->accepted_at) {
      throw AcceptConflict(
          now ? "fit " + std::to_string(now->id) + " of session " + std::to_string(session_id) +
                    " was accepted by " + now->accepted_by.value_or("someone") + " at " +
                    now->accepted_at.value_or("?") + " while fit " + std::to_string(fit_id) +
                    " was being accepted; nothing was changed (look again, then accept)"
              : "the accepted fit of session " + std::to_string(session_id) +
                    " was withdrawn meanwhile; nothing was changed (look again, then accept)");
    }
  }
  auto demote_use = db_.cached(
      "UPDATE fits SET status = 'candidate', accepted_by = NULL, accepted_at = NULL "
      "WHERE session_id = ? AND status = 'accepted'");
  Statement& demote = *demote_use;
  demote.bind(1, session_id);
  demote.run();
  auto accept_use = db_.cached(
      "UPDATE fits SET status = 'accepted', accepted_by = ?, accepted_at = ? "
      "WHERE session_id = ? AND id = ?");
  Statement& accept = *accept_use;
  accept.bind(1, by).bind(2, utc_now_iso8601()).bind(3, session_id).bind(4, fit_id);
  accept.run();
  if (event) add_event(session_id, "fit-accepted", *event);  // a savepoint inside this scope
  scope.commit();
}

std::optional<FitRecord> Store::accepted_fit(int64_t session_id, FitReadings readings) const {
  require_session(session_id);
  auto query_use = db_.cached(std::string("SELECT ") + kFitColumns +
                              "WHERE session_id = ? AND status = 'accepted'");
  Statement& query = *query_use;
  query.bind(1, session_id);
  if (!query.step()) return std::nullopt;
  return read_fit(query, readings);
}

std::vector<FitRecord> Store::fits(int64_t session_id, FitReadings readings) const {
  require_session(session_id);
  auto query_use =
      db_.cached(std::string("SELECT ") + kFitColumns + "WHERE session_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<FitRecord> records;
  while (query.step()) records.push_back(read_fit(query, readings));
  return records;
}

SessionFitHeads Store::fit_heads(int64_t session_id) const {
  require_session(session_id);
  // Two rows at most: the accepted fit and the newest (one row when they are the same).
  auto query_use = db_.cached(
      "SELECT id, session_id, model, after_rms_nt, status, reasons, accepted_by, accepted_at "
      "FROM fits WHERE session_id = ? AND (status = 'accepted' OR id = "
      "(SELECT MAX(id) FROM fits WHERE session_id = ?)) ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, session_id).bind(2, session_id);
  SessionFitHeads heads;
  while (query.step()) {
    FitHead head;
    head.id = query.get_int(0);
    head.session_id = query.get_int(1);
    head.model = query.get_text(2);
    if (!query.is_null(3)) head.after_rms_nT = query.get_double(3);
    head.status = fit_status_from_string(query.get_text(4));
    try {
      head.reasons = nlohmann::json::parse(query.get_text(5)).get<std::vector<std::string>>();
    } catch (const nlohmann::json::exception& e) {
      throw Error("fit " + std::to_string(head.id) + ": stored reasons do not parse: " + e.what(),
                  SQLITE_MISMATCH);
    }
    if (!query.is_null(6)) head.accepted_by = query.get_text(6);
    if (!query.is_null(7)) head.accepted_at = query.get_text(7);
    if (head.status == FitStatus::kAccepted) heads.accepted = head;
    heads.latest = std::move(head);  // ordered by id: the last row is the newest
  }
  return heads;
}

}  // namespace rig::db
