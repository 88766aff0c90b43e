// The calibration store: sessions, steps, samples, fits, events (DESIGN.md, "Store").
// A session is the unit of work, imported (`rig import`) or run on the rig (`rig run`); its
// readings are steps of named phases (`reference` without the carrier, `carrier` with it),
// paired by label, so that one fit path serves both.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rig/db/database.h"
#include "rig/solver/fit.h"
#include "rig/solver/reading.h"
#include "rig/solver/reading_columns.h"

namespace rig::db {

namespace blocks {
struct EncodedBlock;  // db's own layout of imported readings (db/src/reading_blocks.h)
}

// Phase names the paired method uses.
inline constexpr std::string_view kReferencePhase = "reference";
inline constexpr std::string_view kCarrierPhase = "carrier";

enum class SessionStatus { kCreated, kRunning, kCompleted, kInterrupted, kFailed };
std::string_view to_string(SessionStatus status);
SessionStatus session_status_from_string(std::string_view text);  // throws Error if unknown

enum class StepStatus { kPending, kCompleted, kFailed };
std::string_view to_string(StepStatus status);

// Raised for a session or fit id that does not exist: the user's mistake (exit 2).
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NewSession {
  std::string source{};  // "import" or "run"
  std::optional<std::string> sensor{};
  std::optional<std::string> operator_name{};
  std::optional<std::string> notes{};
  std::optional<std::string> source_file{};    // import: the file name as given
  std::optional<std::string> source_sha256{};  // import: of the file's bytes
  std::optional<std::string> rig_profile{};    // run: the profile text as run
  std::optional<std::string> procedure{};      // run: the procedure text as run
  std::optional<std::string> host{};
  std::string tool_version{};
};

// Where a session in the central store came from (rig push): the rig's host, its database file
// and the session's id there, and the SHA-256 of the content pushed (push.h).
struct SessionOrigin {
  std::string host{};
  std::string path{};
  int64_t id = 0;
  std::string content_sha256{};
};

struct SessionRecord {
  int64_t id = 0;         // the store's own: a pushed session has another id centrally
  std::string uuid{};     // the same in every store (schema v8)
  std::string created{};  // UTC ISO-8601
  std::string source{};
  std::optional<std::string> sensor{};
  std::optional<std::string> operator_name{};
  std::optional<std::string> notes{};
  std::optional<std::string> source_file{};
  std::optional<std::string> source_sha256{};
  std::optional<std::string> rig_profile{};
  std::optional<std::string> procedure{};
  std::optional<std::string> host{};
  std::string tool_version{};
  SessionStatus status = SessionStatus::kCreated;
  std::optional<std::string> status_reason{};
  std::string updated{};  // UTC ISO-8601 of the last status change
  int readings = 0;       // reading pairs (carrier steps with a matching reference)
  std::optional<int64_t> latest_fit{};
  std::optional<double> latest_fit_after_rms_nT{};  // over the fit set
  std::optional<solver::Model> latest_fit_model{};
  // Kept with the session as its steps are stored (schema v5), not recounted: steps in any
  // status, completed ones, and completed ones with a field (a vector or a total).
  int steps = 0;
  int steps_completed = 0;
  int field_readings = 0;
  std::optional<SessionOrigin> origin{};  // central store only
};

// One attitude of one phase: commanded and measured angles, the averaged field and its spread.
struct Step {
  std::string phase{};
  int index = 0;  // order within the session's plan
  std::string label{};
  solver::ReadingSet set = solver::ReadingSet::kFit;
  solver::Attitude commanded{};
  std::optional<solver::Attitude> measured{};
  std::optional<solver::Vec3> mean_nT{};    // average of the samples (or the imported vector)
  std::optional<solver::Vec3> stddev_nT{};  // per axis, of the samples
  std::optional<double> total_nT{};         // scalar-only reference total
  std::optional<std::string> started{};     // UTC ISO-8601
  std::optional<std::string> finished{};
  StepStatus status = StepStatus::kPending;
  // Still unstable (or not at rest) after the sampling retries: stored with its figures, and
  // left out of reading_pairs() (so of every fit) unless asked for.
  bool unstable = false;
  // The chamber's measured air temperature as the samples were taken (issue 31), at a
  // temperature point; none without a chamber in use.
  std::optional<double> chamber_C{};
};

struct StepRecord : Step {
  int64_t id = 0;
  int64_t session_id = 0;
  int sample_count = 0;
};

struct StepTemperature {
  std::string phase{};
  std::string label{};
  double mean_C = 0;                  // the sensor's, over the step's samples
  std::optional<double> chamber_C{};  // the chamber's air (Step::chamber_C)
};

struct Sample {
  double t_s = 0;  // seconds since the step started (steady clock)
  solver::Vec3 field_nT = solver::Vec3::Zero();
  std::optional<double> temperature_C{};
};

// A fit's standing (issue 12): every new fit is a candidate unless the quality gates rejected
// it; one fit per session may be accepted, and that is the one exported.
enum class FitStatus { kCandidate, kAccepted, kRejected };
std::string_view to_string(FitStatus status);

struct FitVerdict {
  FitStatus status = FitStatus::kCandidate;  // candidate or rejected when a fit is added
  std::vector<std::string> reasons{};        // why it was rejected, one sentence each
};

struct FitRecord {
  int64_t id = 0;
  int64_t session_id = 0;
  std::string created{};
  solver::FitOptions options{};
  solver::FitResult result{};
  FitStatus status = FitStatus::kCandidate;
  std::vector<std::string> reasons{};
  std::optional<std::string> accepted_by{};
  std::optional<std::string> accepted_at{};
};

struct EventRecord {
  int64_t id = 0;
  std::string time{};
  std::string kind{};
  std::string message{};
};

// The process driving a running session (Store::acquire_lease). process_start tells a pid the
// kernel reused from the process that took the lease; times are UTC ISO-8601.
struct RunLease {
  int64_t session_id = 0;
  std::string host{};
  int64_t pid = 0;
  std::string process_start{};
  std::string acquired{};
  std::string heartbeat{};
};

// Someone else accepted a fit of the session between the accepting person's look and their
// accept: nothing was changed; they are told whose accept won.
class AcceptConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the person accepting a fit saw: the session's accepted fit then (none: nullopt), and
// when it was accepted (the same fit accepted again meanwhile is someone else's decision too).
struct AcceptedBefore {
  std::optional<int64_t> fit{};
  std::optional<std::string> accepted_at{};
};

// Another process holds the session's lease and may still be driving the table.
class LeaseHeld : public Error {
 public:
  LeaseHeld(const std::string& message, RunLease holder)
      : Error(message, 0), holder_(std::move(holder)) {}
  const RunLease& holder() const noexcept { return holder_; }

 private:
  RunLease holder_;
};

// Which of a session's stored pairs a fit was made from (Store::reading_pairs), so that the
// store can keep the fit without a copy of every reading's result and make them again.
struct PairSource {
  bool include_unstable = false;
  int64_t last_carrier_step = 0;  // the highest carrier step id among the pairs
  std::size_t count = 0;
};

// Whether fit records come with their per-reading results (FitResult::readings), which for a
// fit of many readings are made again from the session's readings when asked for.
enum class FitReadings { kWith, kWithout };

// A fit as a list names it, from its row's own columns: the stored result (parameters,
// covariance, statistics) is not parsed, so a page of sessions costs one query a session however
// large its fits are (Store::fit_heads).
struct FitHead {
  int64_t id = 0;
  int64_t session_id = 0;
  std::string model{};                   // solver::to_string of the fit's model
  std::optional<double> after_rms_nT{};  // the fit set's after RMS, none where it has none
  FitStatus status = FitStatus::kCandidate;
  std::vector<std::string> reasons{};
  std::optional<std::string> accepted_by{};
  std::optional<std::string> accepted_at{};
};

// A session's accepted fit and its latest fit, heads only; both are the same fit when the
// latest is the accepted one, and both are empty for a session without fits.
struct SessionFitHeads {
  std::optional<FitHead> accepted{};
  std::optional<FitHead> latest{};
};

// What Store::find_sessions selects; every field given must match.
struct SessionQuery {
  std::optional<std::string> sensor{};  // a part of the serial
  std::optional<SessionStatus> status{};
  std::optional<std::string> procedure{};  // the `name` of the procedure the session ran
  std::optional<std::string> tag{};
  std::optional<std::string> created_from{};  // UTC date or time, ISO-8601, inclusive
  std::optional<std::string> created_to{};    // exclusive
};

struct SessionSearch {
  int64_t total = 0;  // sessions that match, over all pages
  std::vector<SessionRecord> sessions{};
};

// A batch (schema v11, issue 29): one run of several sensors, a session per sensor, each under
// the rig profile's slot it was mounted in. The first member's session holds the run's lease.
struct BatchMember {
  std::string slot{};
  int64_t session_id = 0;
};
struct BatchRecord {
  int64_t id = 0;
  std::string created{};  // UTC ISO-8601
  std::optional<std::string> host{};
  std::vector<BatchMember> members{};  // in slot order
};

// The `name = "..."` of a procedure's TOML text, read from its top-level keys without a TOML
// parser (db/ has none): empty when there is none.
std::string procedure_name(std::string_view procedure_toml);

class Store {
 public:
  explicit Store(const std::filesystem::path& path,
                 Database::Mode mode = Database::Mode::kReadWrite);
  Database& database() { return db_; }
  const Database& database() const { return db_; }
  const std::filesystem::path& database_path() const { return db_.path(); }

  int64_t create_session(const NewSession& session);
  std::vector<SessionRecord> sessions() const;
  SessionRecord session(int64_t id) const;  // throws NotFound
  // The id here of the session with this UUID (schema v8), if this store has it.
  std::optional<int64_t> session_id_by_uuid(std::string_view uuid) const;
  void set_session_status(int64_t id, SessionStatus status,
                          std::optional<std::string> reason = std::nullopt);

  // Stores a step with its samples; one transaction unless the caller holds one.
  int64_t add_step(int64_t session_id, const Step& step, std::span<const Sample> samples = {});
  // Imported readings (schema v6), stored compactly: a row of up to 1024 readings. A session
  // holds imported readings or steps, not both, and gets its readings in one call: this throws
  // std::logic_error for a session that has steps or readings already, and
  // std::invalid_argument for a duplicate label, a label with a newline, or readings with
  // both reference forms (vectors and totals). They read back as steps do: each reading is a
  // completed reference step and a completed carrier step of its index, in steps() and
  // visit_steps() (with id 0: they have no row of their own), a pair in reading_pairs(), and
  // in the session's counts. On its own, one transaction; inside a caller's, part of it.
  void add_readings(int64_t session_id, std::span<const solver::ReadingPair> readings);
  // The same a block at a time, for db's CSV import, which streams its file (csv_import.cpp)
  // and has checked the labels: inside the caller's transaction, begin_readings (the
  // std::logic_error above), then each block of up to 1024 readings in order from index 0,
  // then finish_readings with their count.
  void begin_readings(int64_t session_id) const;
  void add_reading_block(int64_t session_id, int64_t first, const blocks::EncodedBlock& block);
  void finish_readings(int64_t session_id, int64_t count);
  // Records the sha256 (hex) of the file an imported session came from, once it is read.
  void set_source_sha256(int64_t session_id, const std::string& sha256);
  std::vector<StepRecord> steps(int64_t session_id) const;
  // The steps in plan order from `offset`, at most `limit` of them (all when empty), one at a
  // time: a listing of 10^6 steps in the memory of one.
  void visit_steps(int64_t session_id, int64_t offset, std::optional<int64_t> limit,
                   const std::function<void(const StepRecord&)>& visit) const;
  // Whether the session holds imported readings (schema v6): its steps are those readings', with
  // no times and none unstable.
  bool has_reading_blocks(int64_t session_id) const;
  std::vector<Sample> samples(int64_t step_id) const;
  // "phase label" of each step stored unstable, in plan order (without reading the others).
  std::vector<std::string> unstable_steps(int64_t session_id) const;
  // The mean of each step's sample temperatures (the sensor's), for the steps that have any
  // (issue 31: the thermal fit's T per reading), with the chamber's air where stored.
  std::vector<StepTemperature> step_temperatures(int64_t session_id) const;
  // Whether any step of the session stored the chamber's temperature (rig show's column).
  bool has_chamber_temperatures(int64_t session_id) const;

  // The session's completed carrier steps paired with its reference steps by label.
  // A carrier step without a completed reference is skipped (no pair, no error), and so is a
  // pair with an unstable step unless `include_unstable`. Ordered by the carrier steps' plan
  // index. Like steps(), fits() and events(): NotFound for an unknown session.
  // `source`, when given, is set to what add_fit needs to store a fit of these pairs compactly.
  std::vector<solver::ReadingPair> reading_pairs(int64_t session_id, bool include_unstable = false,
                                                 PairSource* source = nullptr) const;
  // The same pairs as columns (solver::ReadingColumns), what a fit of a large session reads:
  // an import's blocks are decoded one at a time into them, never all as pairs.
  solver::ReadingColumns reading_columns(int64_t session_id, bool include_unstable = false,
                                         PairSource* source = nullptr) const;

  // With `source` (from reading_pairs), a paired fit (affine or scalar) of those pairs is
  // stored without its per-reading results: its flags and cross-validated errors only; they
  // are made again from the readings and the correction when read, the same numbers.
  int64_t add_fit(int64_t session_id, const solver::FitOptions& options,
                  const solver::FitResult& result, const FitVerdict& verdict = {},
                  const std::optional<PairSource>& source = std::nullopt);
  // Makes `fit_id` the session's accepted fit (the one accepted before becomes a candidate
  // again), recorded with `by` and the time, in one transaction. Throws NotFound. With `seen`,
  // throws AcceptConflict, changing nothing, when the session's accepted fit is no longer the
  // one seen: two people accepting at once, one wins and the other is told (the session row
  // is locked for the check on PostgreSQL; SQLite's writers are serialized anyway). `event`,
  // when given, is recorded as a "fit-accepted" event in the same transaction.
  void accept_fit(int64_t session_id, int64_t fit_id, const std::string& by,
                  std::optional<AcceptedBefore> seen = std::nullopt,
                  const std::optional<std::string>& event = std::nullopt);
  std::optional<FitRecord> accepted_fit(int64_t session_id,
                                        FitReadings readings = FitReadings::kWith) const;
  // A fit's per-reading results a block at a time, in the fit's order (issue 25): the numbers
  // of fit(session_id, fit_id).result.readings in the memory of one block. A fit stored
  // compactly is evaluated again block by block on the pairs it was made from, which come with
  // its results; a fit stored with its results gives them a block at a time, without pairs.
  // `visit` returns false to stop the visit (a page whose client went away). Throws NotFound,
  // and Error when the fit's pairs changed since it was made (as fit() does).
  using FitReadingsVisit =
      std::function<bool(std::size_t first, std::span<const solver::ReadingResult> readings,
                         std::span<const solver::ReadingPair> pairs)>;
  void visit_fit_readings(int64_t session_id, int64_t fit_id, const FitReadingsVisit& visit) const;
  // The given fit of the session, or its latest when fit_id is empty. Throws NotFound.
  FitRecord fit(int64_t session_id, std::optional<int64_t> fit_id = std::nullopt,
                FitReadings readings = FitReadings::kWith) const;
  std::vector<FitRecord> fits(int64_t session_id, FitReadings readings = FitReadings::kWith) const;
  // The accepted and the latest fit's heads, in one query. Throws NotFound for no session.
  SessionFitHeads fit_heads(int64_t session_id) const;

  void add_event(int64_t session_id, std::string_view kind, std::string_view message);

  // Batches (store_batches.cpp). create_batch groups existing sessions, none in a batch yet.
  int64_t create_batch(std::span<const BatchMember> members,
                       const std::optional<std::string>& host);
  BatchRecord batch(int64_t id) const;  // throws NotFound
  std::optional<int64_t> batch_of(int64_t session_id) const;
  std::vector<EventRecord> events(int64_t session_id) const;

  // Takes the session's run lease for `lease` (session_id, host, pid, process_start; the times
  // are set here), in one write transaction. A lease already there is replaced only when
  // `may_take_over(holder)` says so; else LeaseHeld. Throws NotFound for an unknown session.
  void acquire_lease(const RunLease& lease,
                     const std::function<bool(const RunLease& holder)>& may_take_over);
  // Refreshes the heartbeat of our lease; false when it is no longer ours (taken over).
  bool touch_lease(int64_t session_id, int64_t pid);
  // Gives the lease back (when it is still ours); never throws.
  void release_lease(int64_t session_id, int64_t pid) noexcept;
  std::vector<RunLease> leases() const;
  // Marks a session left `running` by a process that is gone as interrupted with `reason`,
  // drops its lease and records an event, in one transaction. False when the session is no
  // longer running or its lease changed hands meanwhile (`pid` 0: it had none).
  bool interrupt_abandoned(int64_t session_id, int64_t pid, const std::string& reason);

  // Session administration (issue 14: rig tag, rig note, rig delete, rig serve; store_admin.cpp).
  // Each change is one write transaction with an event that says what changed and who did it.

  // One page of the sessions that match `query`, newest first, and how many match in all.
  SessionSearch find_sessions(const SessionQuery& query, int64_t offset, int64_t limit) const;
  // The session's tags, in name order (schema: session_tags). Throws NotFound.
  std::vector<std::string> tags(int64_t session_id) const;
  // Adds the tags the session does not have yet; removes the given ones it has. A tag is 1 to
  // 64 characters of UTF-8 without control characters or surrounding spaces
  // (std::invalid_argument otherwise, before anything is written). Returns the tags after.
  std::vector<std::string> add_tags(int64_t session_id, std::span<const std::string> tags,
                                    const std::string& by);
  std::vector<std::string> remove_tags(int64_t session_id, std::span<const std::string> tags,
                                       const std::string& by);
  // Replaces the session's notes (empty: none), the old text kept in the event.
  void set_notes(int64_t session_id, const std::string& notes, const std::string& by);
  // Corrects the sensor serial recorded with the session (empty: none), the old one in the event.
  void set_sensor(int64_t session_id, const std::string& sensor, const std::string& by);
  // Deletes the session and everything of it (steps or reading blocks, samples, fits, events,
  // tags), in one
  // transaction. Refused (LeaseHeld) while a process holds its run lease. Throws NotFound.
  void delete_session(int64_t session_id);

 private:
  void require_session(int64_t id) const;  // throws NotFound
  struct StepCounts {
    int64_t steps = 0, completed = 0, fields = 0, pairs = 0;
  };
  int64_t insert_step(int64_t session_id, const Step& step, std::span<const Sample> samples,
                      StepCounts* counts);
  void count_step(int64_t session_id, const Step& step, StepCounts* counts) const;
  void add_counts(int64_t session_id, const StepCounts& counts);
  bool in_transaction() const;
  // `source`, when given, is set to the pairs a fit stored compactly was made from.
  FitRecord read_fit(const Statement& row, FitReadings readings,
                     std::optional<PairSource>* source = nullptr) const;
  void make_readings_again(const PairSource& source, std::span<const std::byte> cv_after,
                           FitRecord* fit) const;
  std::vector<solver::ReadingPair> pairs_up_to(int64_t session_id, bool include_unstable,
                                               int64_t last_carrier_step, PairSource* source) const;
  // The same pairs appended to `*pairs` a block at a time (at most `block` of them, or one
  // stored block of an import), `visit` told the index of the first of those in *pairs after
  // each (it clears *pairs to go on block by block, returns false to stop); returns the
  // highest carrier step id.
  int64_t visit_pairs_up_to(int64_t session_id, bool include_unstable, int64_t last_carrier_step,
                            std::size_t block, std::vector<solver::ReadingPair>* pairs,
                            const std::function<bool(std::size_t first)>& visit) const;
  void refuse_steps_for_imported(int64_t session_id) const;
  // The blocks that hold imported readings `first` .. first + limit - 1 (to the last when
  // empty), in order: each is appended to `*readings`, then `visit` is told where it started
  // (and returns false to stop there).
  void visit_reading_blocks(int64_t session_id, int64_t first, std::optional<int64_t> limit,
                            std::vector<solver::ReadingPair>* readings,
                            const std::function<bool(int64_t first_index)>& visit) const;
  void visit_imported_steps(int64_t session_id, int64_t offset, std::optional<int64_t> limit,
                            const std::function<void(const StepRecord&)>& visit) const;

  Database db_;
};

// UTC now as ISO-8601 with milliseconds, e.g. 2026-12-14T08:05:48.123Z.
std::string utc_now_iso8601();

// A random (version 4) UUID in its 36-character text form.
std::string new_uuid();
bool is_uuid(std::string_view text);

}  // namespace rig::db
