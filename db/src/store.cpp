// The calibration store over the schema of migrations.cpp.
#include "rig/db/store.h"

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
#include "rig/solver/huge_pages.h"
#include "utf8.h"
#include "write_scope.h"

namespace rig::db {
namespace {

using solver::Vec3;

Statement& bind_vec(Statement& s, int first, const std::optional<Vec3>& v) {
  for (int i = 0; i < 3; ++i) {
    if (v) {
      s.bind(first + i, (*v)(i));
    } else {
      s.bind_null(first + i);
    }
  }
  return s;
}

std::optional<Vec3> get_vec(const Statement& s, int first) {
  if (s.is_null(first)) return std::nullopt;
  return Vec3(s.get_double(first), s.get_double(first + 1), s.get_double(first + 2));
}

solver::ReadingSet set_from_column(const Statement& s, int column) {
  const std::string text = s.get_text(column);
  const auto set = solver::reading_set_from_string(text);
  // The schema's CHECK admits only fit and test; anything else is a corrupt file.
  if (!set) throw Error("unknown reading set '" + text + "' in the database", SQLITE_CORRUPT);
  return *set;
}

StepStatus step_status_from_string(std::string_view text) {
  if (text == "pending") return StepStatus::kPending;
  if (text == "completed") return StepStatus::kCompleted;
  if (text == "failed") return StepStatus::kFailed;
  throw Error("unknown step status '" + std::string(text) + "'", SQLITE_CORRUPT);
}

// Column lists shared by the SELECT and the function that reads its rows.
constexpr const char* kSessionColumns =
    "s.id, s.created, s.source, s.sensor, s.operator, s.notes, s.source_file, "
    "s.source_sha256, s.rig_profile, s.procedure, s.host, s.tool_version, s.status, "
    "s.status_reason, s.updated, "
    "s.pair_count, f.id, f.after_rms_nt, f.model, s.step_count, s.completed_count, "
    "s.field_count, s.uuid, s.origin_host, s.origin_path, s.origin_id, s.content_sha256 "
    "FROM sessions AS s "
    "LEFT JOIN fits AS f ON f.id = (SELECT max(id) FROM fits WHERE session_id = s.id) ";

SessionRecord read_session(const Statement& s) {
  SessionRecord r;
  r.id = s.get_int(0);
  r.created = s.get_text(1);
  r.source = s.get_text(2);
  r.sensor = s.get_optional_text(3);
  r.operator_name = s.get_optional_text(4);
  r.notes = s.get_optional_text(5);
  r.source_file = s.get_optional_text(6);
  r.source_sha256 = s.get_optional_text(7);
  r.rig_profile = s.get_optional_text(8);
  r.procedure = s.get_optional_text(9);
  r.host = s.get_optional_text(10);
  r.tool_version = s.get_text(11);
  r.status = session_status_from_string(s.get_text(12));
  r.status_reason = s.get_optional_text(13);
  r.updated = s.get_text(14);
  r.readings = static_cast<int>(s.get_int(15));
  r.latest_fit = s.get_optional_int(16);
  r.latest_fit_after_rms_nT = s.get_optional_double(17);
  if (r.latest_fit) {
    const std::string model = s.get_text(18);
    r.latest_fit_model = solver::model_from_string(model);
    if (!r.latest_fit_model)
      throw Error("unknown model '" + model + "' of fit " + std::to_string(*r.latest_fit),
                  SQLITE_CORRUPT);
  }
  r.steps = static_cast<int>(s.get_int(19));
  r.steps_completed = static_cast<int>(s.get_int(20));
  r.field_readings = static_cast<int>(s.get_int(21));
  r.uuid = s.get_text(22);
  if (!s.is_null(23)) {
    r.origin = SessionOrigin{s.get_text(23), s.get_text(24), s.get_int(25),
                             s.get_optional_text(26).value_or("")};
  }
  return r;
}

constexpr const char* kStepColumns =
    "id, session_id, phase, idx, label, reading_set, cmd_phi_deg, cmd_gamma_deg, "
    "cmd_theta_deg, meas_phi_deg, meas_gamma_deg, meas_theta_deg, mean_x_nt, mean_y_nt, "
    "mean_z_nt, std_x_nt, std_y_nt, std_z_nt, total_nt, started, finished, status, "
    "(SELECT count(*) FROM samples WHERE step_id = steps.id), unstable ";

StepRecord read_step(const Statement& s) {
  StepRecord r;
  r.id = s.get_int(0);
  r.session_id = s.get_int(1);
  r.phase = s.get_text(2);
  r.index = static_cast<int>(s.get_int(3));
  r.label = s.get_text(4);
  r.set = set_from_column(s, 5);
  r.commanded = {s.get_double(6), s.get_double(7), s.get_double(8)};
  if (!s.is_null(9))
    r.measured = solver::Attitude{s.get_double(9), s.get_double(10), s.get_double(11)};
  r.mean_nT = get_vec(s, 12);
  r.stddev_nT = get_vec(s, 15);
  r.total_nT = s.get_optional_double(18);
  r.started = s.get_optional_text(19);
  r.finished = s.get_optional_text(20);
  r.status = step_status_from_string(s.get_text(21));
  r.sample_count = static_cast<int>(s.get_int(22));
  r.unstable = s.get_int(23) != 0;
  return r;
}

constexpr const char* kFitColumns =
    "id, session_id, created, options, result, status, reasons, accepted_by, accepted_at, "
    "cv_after FROM fits ";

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

std::string_view to_string(SessionStatus status) {
  switch (status) {
    case SessionStatus::kCreated:
      return "created";
    case SessionStatus::kRunning:
      return "running";
    case SessionStatus::kCompleted:
      return "completed";
    case SessionStatus::kInterrupted:
      return "interrupted";
    case SessionStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

SessionStatus session_status_from_string(std::string_view text) {
  for (auto status : {SessionStatus::kCreated, SessionStatus::kRunning, SessionStatus::kCompleted,
                      SessionStatus::kInterrupted, SessionStatus::kFailed}) {
    if (to_string(status) == text) return status;
  }
  throw Error("unknown session status '" + std::string(text) + "'", SQLITE_CORRUPT);
}

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kPending:
      return "pending";
    case StepStatus::kCompleted:
      return "completed";
    case StepStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string utc_now_iso8601() {
  using std::chrono::system_clock;
  const auto now = std::chrono::floor<std::chrono::milliseconds>(system_clock::now());
  const auto whole = std::chrono::floor<std::chrono::seconds>(now);
  const std::time_t time = system_clock::to_time_t(whole);
  const auto millis = static_cast<int>((now - whole).count());
  std::tm utc{};
  gmtime_r(&time, &utc);
  char text[64];  // room for any int fields, which -Wformat-truncation checks
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, millis);
  return text;
}

std::string new_uuid() {
  static thread_local std::mt19937_64 bits{std::random_device{}()};
  const uint64_t high = (bits() & ~0xf000ULL) | 0x4000ULL;                        // version 4
  const uint64_t low = (bits() & 0x3fffffffffffffffULL) | 0x8000000000000000ULL;  // variant 1
  char text[40];
  std::snprintf(text, sizeof text, "%08llx-%04llx-%04llx-%04llx-%012llx",
                static_cast<unsigned long long>(high >> 32),
                static_cast<unsigned long long>((high >> 16) & 0xffff),
                static_cast<unsigned long long>(high & 0xffff),
                static_cast<unsigned long long>(low >> 48),
                static_cast<unsigned long long>(low & 0xffffffffffffULL));
  return text;
}

bool is_uuid(std::string_view text) {
  if (text.size() != 36) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash != (text[i] == '-')) return false;
    if (!dash && !std::isxdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  return true;
}

Store::Store(const std::filesystem::path& path, Database::Mode mode) : db_(path, mode) {}

bool Store::in_transaction() const { return db_.in_transaction(); }

void Store::require_session(int64_t id) const {
  auto query_use = db_.cached("SELECT 1 FROM sessions WHERE id = ?");
  Statement& query = *query_use;
  query.bind(1, id);
  if (!query.step()) {
    throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
  }
}

FitRecord Store::read_fit(const Statement& s, FitReadings readings) const {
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
  return r;
}

// The per-reading results of a fit stored without them: evaluated again on the pairs it was
// made from (solver::evaluate: the same numbers), with its outlier flags and its
// cross-validated errors.
void Store::make_readings_again(const PairSource& source, std::span<const std::byte> cv_after,
                                FitRecord* fit) const {
  const std::string which =
      "fit " + std::to_string(fit->id) + " of session " + std::to_string(fit->session_id);
  const auto pairs =
      pairs_up_to(fit->session_id, source.include_unstable, source.last_carrier_step, nullptr);
  if (pairs.size() != source.count) {
    throw Error(which + " was made from " + std::to_string(source.count) +
                    " reading pairs, and the session now has " + std::to_string(pairs.size()) +
                    " up to the same step: its readings changed after the fit",
                SQLITE_CORRUPT);
  }
  if (!cv_after.empty() && cv_after.size() != 8 * pairs.size()) {
    throw Error(which + ": its cross-validated errors are " + std::to_string(cv_after.size()) +
                    " bytes for " + std::to_string(pairs.size()) + " readings",
                SQLITE_CORRUPT);
  }
  solver::FitResult& result = fit->result;
  result.readings = solver::evaluate(pairs, result.M, result.b);
  const std::unordered_set<std::string> outliers(result.outliers.begin(), result.outliers.end());
  for (std::size_t i = 0; i < result.readings.size(); ++i) {
    solver::ReadingResult& reading = result.readings[i];
    reading.outlier = outliers.contains(reading.label);
    if (cv_after.empty()) continue;
    const double cv = cv_after_at(cv_after, i);
    if (!std::isnan(cv)) reading.cv_after_nT = cv;
  }
}

int64_t Store::create_session(const NewSession& session) {
  // JSON (show --json, exports) can carry only UTF-8: refuse other bytes where they come in.
  for (const auto& [field, text] :
       {std::pair{"sensor", &session.sensor}, std::pair{"operator", &session.operator_name},
        std::pair{"notes", &session.notes}}) {
    if (*text && !valid_utf8(**text))
      throw std::invalid_argument(std::string(field) + " is not valid UTF-8");
  }
  auto insert_use = db_.cached(
      "INSERT INTO sessions (created, updated, source, sensor, operator, notes, "
      "source_file, source_sha256, rig_profile, procedure, host, tool_version, uuid) "
      "VALUES (?1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, utc_now_iso8601())
      .bind(2, session.source)
      .bind(3, session.sensor)
      .bind(4, session.operator_name)
      .bind(5, session.notes)
      .bind(6, session.source_file)
      .bind(7, session.source_sha256)
      .bind(8, session.rig_profile)
      .bind(9, session.procedure)
      .bind(10, session.host)
      .bind(11, session.tool_version)
      .bind(12, new_uuid());
  insert.step();
  const int64_t id = insert.get_int(0);
  insert.reset();
  return id;
}

std::vector<SessionRecord> Store::sessions() const {
  auto query_use = db_.cached(std::string("SELECT ") + kSessionColumns + "ORDER BY s.id");
  Statement& query = *query_use;
  std::vector<SessionRecord> records;
  while (query.step()) records.push_back(read_session(query));
  return records;
}

std::optional<int64_t> Store::session_id_by_uuid(std::string_view uuid) const {
  auto query_use = db_.cached("SELECT id FROM sessions WHERE uuid = ?");
  query_use->bind(1, uuid);
  if (!query_use->step()) return std::nullopt;
  return query_use->get_int(0);
}

SessionRecord Store::session(int64_t id) const {
  auto query_use = db_.cached(std::string("SELECT ") + kSessionColumns + "WHERE s.id = ?");
  Statement& query = *query_use;
  query.bind(1, id);
  if (!query.step()) {
    throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
  }
  return read_session(query);
}

void Store::set_session_status(int64_t id, SessionStatus status,
                               std::optional<std::string> reason) {
  auto update_use = db_.cached(
      "UPDATE sessions SET status = ?, status_reason = ?, updated = ? "
      "WHERE id = ? RETURNING id");
  Statement& update = *update_use;
  update.bind(1, to_string(status)).bind(2, reason).bind(3, utc_now_iso8601()).bind(4, id);
  const bool found = update.step();
  update.reset();
  if (!found) throw NotFound("no session " + std::to_string(id) + " in " + db_.path().string());
}

int64_t Store::add_step(int64_t session_id, const Step& step, std::span<const Sample> samples) {
  WriteScope scope(db_);
  require_session(session_id);
  refuse_steps_for_imported(session_id);
  StepCounts counts;
  const int64_t step_id = insert_step(session_id, step, samples, &counts);
  add_counts(session_id, counts);
  scope.commit();
  return step_id;
}

// What a new step adds to its session's counts (schema v5). The pairing rule is that of the
// reading_pairs view: a completed carrier step with a mean and a completed reference step of
// the same label with a mean or a total; the step completes a pair when its partner is there.
void Store::count_step(int64_t session_id, const Step& step, StepCounts* counts) const {
  ++counts->steps;
  if (step.status != StepStatus::kCompleted) return;
  ++counts->completed;
  const bool field = step.mean_nT || step.total_nT;
  if (field) ++counts->fields;
  const bool carrier = step.phase == kCarrierPhase && step.mean_nT;
  const bool reference = step.phase == kReferencePhase && field;
  if (!carrier && !reference) return;
  auto partner_use = db_.cached(
      "SELECT 1 FROM steps WHERE session_id = ? AND phase = ? AND label = ? "
      "AND status = 'completed' AND (mean_x_nt IS NOT NULL OR (? AND total_nt IS NOT NULL))");
  Statement& partner = *partner_use;
  partner.bind(1, session_id)
      .bind(2, carrier ? kReferencePhase : kCarrierPhase)
      .bind(3, step.label)
      .bind(4, static_cast<int64_t>(carrier ? 1 : 0));  // a reference may give a total only
  if (partner.step()) ++counts->pairs;
}

void Store::add_counts(int64_t session_id, const StepCounts& counts) {
  auto update_use = db_.cached(
      "UPDATE sessions SET step_count = step_count + ?, completed_count = completed_count + ?, "
      "field_count = field_count + ?, pair_count = pair_count + ? WHERE id = ?");
  Statement& update = *update_use;
  update.bind(1, counts.steps)
      .bind(2, counts.completed)
      .bind(3, counts.fields)
      .bind(4, counts.pairs)
      .bind(5, session_id);
  update.run();
}

int64_t Store::insert_step(int64_t session_id, const Step& step, std::span<const Sample> samples,
                           StepCounts* counts) {
  if (const auto problem = label_problem(step.label))
    throw std::invalid_argument("step " + std::to_string(step.index) + " of phase " + step.phase +
                                ": label " + *problem);
  count_step(session_id, step, counts);  // before the insert: a step is not its own partner
  auto insert_use = db_.cached(
      "INSERT INTO steps (session_id, phase, idx, label, reading_set, cmd_phi_deg, "
      "cmd_gamma_deg, cmd_theta_deg, meas_phi_deg, meas_gamma_deg, meas_theta_deg, "
      "mean_x_nt, mean_y_nt, mean_z_nt, std_x_nt, std_y_nt, std_z_nt, total_nt, "
      "started, finished, status, unstable) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
  Statement& insert = *insert_use;
  insert.bind(1, session_id)
      .bind(2, step.phase)
      .bind(3, step.index)
      .bind(4, step.label)
      .bind(5, to_string(step.set))
      .bind(6, step.commanded.phi_deg)
      .bind(7, step.commanded.gamma_deg)
      .bind(8, step.commanded.theta_deg);
  if (step.measured) {
    insert.bind(9, step.measured->phi_deg)
        .bind(10, step.measured->gamma_deg)
        .bind(11, step.measured->theta_deg);
  } else {
    insert.bind_null(9).bind_null(10).bind_null(11);
  }
  bind_vec(insert, 12, step.mean_nT);
  bind_vec(insert, 15, step.stddev_nT);
  insert.bind(18, step.total_nT)
      .bind(19, step.started)
      .bind(20, step.finished)
      .bind(21, to_string(step.status))
      .bind(22, static_cast<int64_t>(step.unstable ? 1 : 0));
  insert.step();
  const int64_t step_id = insert.get_int(0);
  insert.reset();

  if (!samples.empty()) {  // an imported step has none
    auto sample_use = db_.cached(
        "INSERT INTO samples (step_id, t_s, x_nt, y_nt, z_nt, temperature_c) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    Statement& sample = *sample_use;
    for (const auto& s : samples) {
      sample.bind(1, step_id).bind(2, s.t_s);
      bind_vec(sample, 3, s.field_nT);
      sample.bind(6, s.temperature_C);
      sample.run();
    }
  }
  return step_id;
}

std::vector<StepRecord> Store::steps(int64_t session_id) const {
  std::vector<StepRecord> records;
  visit_steps(session_id, 0, std::nullopt,
              [&records](const StepRecord& step) { records.push_back(step); });
  return records;
}

void Store::visit_steps(int64_t session_id, int64_t offset, std::optional<int64_t> limit,
                        const std::function<void(const StepRecord&)>& visit) const {
  if (offset < 0 || (limit && *limit < 0))
    throw std::invalid_argument("a step offset and limit cannot be negative");
  require_session(session_id);
  if (has_reading_blocks(session_id)) {
    visit_imported_steps(session_id, offset, limit, visit);
    return;
  }
  auto query_use = db_.cached(std::string("SELECT ") + kStepColumns +
                              "FROM steps WHERE session_id = ? ORDER BY idx, id LIMIT ? OFFSET ?");
  Statement& query = *query_use;
  query.bind(1, session_id)
      .bind(2, limit.value_or(std::numeric_limits<int64_t>::max()))  // both stores' "no limit"
      .bind(3, offset);
  while (query.step()) visit(read_step(query));
}

std::vector<Sample> Store::samples(int64_t step_id) const {
  auto query_use = db_.cached(
      "SELECT t_s, x_nt, y_nt, z_nt, temperature_c FROM samples "
      "WHERE step_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, step_id);
  std::vector<Sample> records;
  while (query.step()) {
    records.push_back({query.get_double(0), *get_vec(query, 1), query.get_optional_double(4)});
  }
  return records;
}

std::vector<std::string> Store::unstable_steps(int64_t session_id) const {
  require_session(session_id);
  auto query_use = db_.cached(
      "SELECT phase, label FROM steps WHERE session_id = ? AND unstable = 1 ORDER BY idx, id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<std::string> names;
  while (query.step()) names.push_back(query.get_text(0) + " " + query.get_text(1));
  return names;
}

std::vector<solver::ReadingPair> Store::reading_pairs(int64_t session_id, bool include_unstable,
                                                      PairSource* source) const {
  return pairs_up_to(session_id, include_unstable, std::numeric_limits<int64_t>::max(), source);
}

std::vector<solver::ReadingPair> Store::pairs_up_to(int64_t session_id, bool include_unstable,
                                                    int64_t last_carrier_step,
                                                    PairSource* source) const {
  require_session(session_id);
  std::vector<solver::ReadingPair> pairs;
  pairs.reserve(static_cast<std::size_t>(session(session_id).readings));  // the kept count
  solver::advise_huge_pages(pairs.data(), pairs.capacity() * sizeof(solver::ReadingPair));
  if (has_reading_blocks(session_id)) {  // imported: no unstable steps, no steps added later
    visit_reading_blocks(session_id, 0, std::nullopt, &pairs, [](int64_t) {});
    if (source) *source = {include_unstable, 0, pairs.size()};
    return pairs;
  }
  // The pairing rule is the reading_pairs view of the schema (migrations.cpp).
  auto query_use = db_.cached(
      "SELECT label, reading_set, cmd_phi_deg, cmd_gamma_deg, cmd_theta_deg, "
      "ref_x_nt, ref_y_nt, ref_z_nt, ref_total_nt, meas_x_nt, meas_y_nt, meas_z_nt, "
      "carrier_step_id FROM reading_pairs WHERE session_id = ? AND (? OR unstable = 0) "
      "AND carrier_step_id <= ? ORDER BY idx, carrier_step_id");
  Statement& query = *query_use;
  query.bind(1, session_id)
      .bind(2, static_cast<int64_t>(include_unstable ? 1 : 0))
      .bind(3, last_carrier_step);
  int64_t last = 0;
  while (query.step()) {
    const solver::Attitude attitude{query.get_double(2), query.get_double(3), query.get_double(4)};
    const Vec3 measured = *get_vec(query, 9);
    // A reference vector wins over a stored total: the total is derived from it.
    if (const auto reference = get_vec(query, 5)) {
      pairs.push_back(solver::make_vector_pair(query.get_text(0), set_from_column(query, 1),
                                               attitude, *reference, measured));
    } else {
      pairs.push_back(solver::make_scalar_pair(query.get_text(0), set_from_column(query, 1),
                                               attitude, query.get_double(8), measured));
    }
    last = std::max(last, query.get_int(12));
  }
  if (source) *source = {include_unstable, last, pairs.size()};
  return pairs;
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
                       std::optional<AcceptedBefore> seen) {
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

void Store::add_event(int64_t session_id, std::string_view kind, std::string_view message) {
  WriteScope scope(db_);
  require_session(session_id);
  auto insert_use =
      db_.cached("INSERT INTO events (session_id, time, kind, message) VALUES (?, ?, ?, ?)");
  Statement& insert = *insert_use;
  insert.bind(1, session_id).bind(2, utc_now_iso8601()).bind(3, kind).bind(4, message);
  insert.run();
  scope.commit();
}

std::vector<EventRecord> Store::events(int64_t session_id) const {
  require_session(session_id);
  auto query_use =
      db_.cached("SELECT id, time, kind, message FROM events WHERE session_id = ? ORDER BY id");
  Statement& query = *query_use;
  query.bind(1, session_id);
  std::vector<EventRecord> records;
  while (query.step()) {
    records.push_back({query.get_int(0), query.get_text(1), query.get_text(2), query.get_text(3)});
  }
  return records;
}

}  // namespace rig::db
