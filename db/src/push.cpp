// rig push: one session of a rig's SQLite store into the central PostgreSQL store (push.h).
#include "rig/db/push.h"

#include <algorithm>
#include <bit>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>

#include "push_content.h"
#include "rig/db/label_rule.h"
#include "write_scope.h"

namespace rig::db {
namespace {

using namespace pushing;  // NOLINT: the push's own vocabulary, push_content.h

// ---- writing centrally ----

void bind_value(Statement& s, int index, const PushValue& v) {
  if (v.null) {
    s.bind_null(index);
    return;
  }
  switch (v.kind) {
    case PushKind::kInt:
      s.bind(index, v.i);
      break;
    case PushKind::kReal:
      s.bind(index, v.d);
      break;
    case PushKind::kText:
      s.bind(index, v.s);
      break;
    case PushKind::kBlob:
      s.bind_blob(index, v.b);
      break;
  }
}

// Rows as multi-row INSERTs of at most ~30 000 parameters (PostgreSQL takes 65 535) and about
// 1 MB, so that 10^5 samples are a few round trips, not 10^5, and a session's 7 MB of reading
// blocks go in statements whose buffers are reused rather than one message of all of them.
// `prefix` values (e.g. the session id) come first in each row, then the row's columns from
// `from`.
constexpr std::size_t kBatchBytes = 1 << 20;

std::size_t size_of(const PushRow& row) {
  std::size_t bytes = 0;
  for (const PushValue& v : row) bytes += 8 + v.s.size() + v.b.size();
  return bytes;
}

int64_t insert_rows(Database& db, const std::string& table, const std::string& prefix_columns,
                    const std::vector<PushValue>& prefix, const std::vector<PushColumn>& columns,
                    std::size_t from, const std::vector<const PushRow*>& rows) {
  if (rows.empty()) return 0;
  const std::size_t per_row = prefix.size() + columns.size() - from;
  const std::size_t batch = std::max<std::size_t>(1, std::min<std::size_t>(1000, 30000 / per_row));
  const std::string head = "INSERT INTO " + table + " (" + prefix_columns +
                           (prefix_columns.empty() ? "" : ", ") + column_list(columns, from) +
                           ") VALUES ";
  std::string row_marks = "(";
  for (std::size_t k = 0; k < per_row; ++k) row_marks += k ? ", ?" : "?";
  row_marks += ")";
  for (std::size_t first = 0, n = 0; first < rows.size(); first += n) {
    std::size_t bytes = 0;
    for (n = 0; n < batch && first + n < rows.size() && (n == 0 || bytes < kBatchBytes); ++n)
      bytes += size_of(*rows[first + n]);
    std::string sql = head;
    for (std::size_t r = 0; r < n; ++r) sql += (r ? ", " : "") + row_marks;
    Statement insert(db, sql);
    int index = 1;
    for (std::size_t r = 0; r < n; ++r) {
      for (const PushValue& v : prefix) bind_value(insert, index++, v);
      const PushRow& row = *rows[first + r];
      for (std::size_t c = from; c < columns.size(); ++c) bind_value(insert, index++, row[c]);
    }
    insert.run();
  }
  return static_cast<int64_t>(rows.size());
}

// A rig's row with its id (the first column) moved to the end, where the central table keeps
// it as origin_fit_id or origin_event_id; and the columns to match.
PushRow origin_last(PushRow row) {
  std::rotate(row.begin(), row.begin() + 1, row.end());
  return row;
}

std::vector<PushColumn> origin_last(const std::vector<PushColumn>& columns, const char* origin) {
  std::vector<PushColumn> out(columns.begin() + 1, columns.end());
  out.push_back({origin, PushKind::kInt});
  return out;
}

std::vector<const PushRow*> all(const std::vector<PushRow>& rows) {
  std::vector<const PushRow*> out;
  out.reserve(rows.size());
  for (const PushRow& r : rows) out.push_back(&r);
  return out;
}

std::vector<int64_t> new_ids(Database& db, const std::string& table, std::size_t n) {
  std::vector<int64_t> ids;
  if (n == 0) return ids;
  Statement query(db, "SELECT nextval(pg_get_serial_sequence(?, 'id')) FROM generate_series(1, ?)");
  query.bind(1, table).bind(2, static_cast<int64_t>(n));
  while (query.step()) ids.push_back(query.get_int(0));
  std::sort(ids.begin(), ids.end());  // in the rig's order: plan order ties break by id
  return ids;
}

struct CentralState {
  int64_t id = 0;
  std::string content_sha256;
  std::map<std::pair<std::string, std::string>, int64_t> steps;  // (phase, label) -> id
  std::set<int64_t> fits, events;                                // origin ids
  bool has_blocks = false;
  bool has_accepted = false;
  bool notes_edited = false, sensor_edited = false;  // there, by a reviewer
  std::string last_pushed;  // the rig's time of the last push that changed it ("": none)
};

std::set<int64_t> origin_ids(Database& db, const char* table, const char* column, int64_t id) {
  Statement q(db, std::string("SELECT ") + column + " FROM " + table +
                      " WHERE session_id = ? AND " + column + " IS NOT NULL");
  q.bind(1, id);
  std::set<int64_t> out;
  while (q.step()) out.insert(q.get_int(0));
  return out;
}

bool exists(Database& db, const std::string& sql, int64_t id) {
  Statement q(db, sql);
  q.bind(1, id);
  return q.step();
}

CentralState central_state(Database& db, int64_t id, std::string sha) {
  CentralState s;
  s.id = id;
  s.content_sha256 = std::move(sha);
  Statement steps(db, "SELECT phase, label, id FROM steps WHERE session_id = ?");
  steps.bind(1, id);
  while (steps.step()) s.steps[{steps.get_text(0), steps.get_text(1)}] = steps.get_int(2);
  s.fits = origin_ids(db, "fits", "origin_fit_id", id);
  s.events = origin_ids(db, "events", "origin_event_id", id);
  s.has_blocks = exists(db, "SELECT 1 FROM reading_blocks WHERE session_id = ?", id);
  s.has_accepted =
      exists(db, "SELECT 1 FROM fits WHERE session_id = ? AND status = 'accepted'", id);
  s.notes_edited = exists(
      db,
      "SELECT 1 FROM events WHERE session_id = ? AND kind = 'notes' AND origin_event_id IS NULL",
      id);
  s.sensor_edited = exists(
      db,
      "SELECT 1 FROM events WHERE session_id = ? AND kind = 'sensor' AND origin_event_id IS NULL",
      id);
  Statement pushed(db, "SELECT max(time) FROM events WHERE session_id = ? AND kind = 'pushed'");
  pushed.bind(1, id);
  if (pushed.step()) s.last_pushed = pushed.get_optional_text(0).value_or("");
  return s;
}

std::string marks(std::size_t n) {
  std::string out;
  for (std::size_t k = 0; k < n; ++k) out += k ? ", ?" : "?";
  return out;
}

void bind_row(Statement& s, const PushRow& row, int first = 1) {
  for (std::size_t c = 0; c < row.size(); ++c) bind_value(s, first + static_cast<int>(c), row[c]);
}

int64_t insert_session(Database& db, const SessionContent& c, const PushOrigin& origin,
                       int64_t local_id, const std::string& sha) {
  const int n = static_cast<int>(kPushSession.size());
  Statement insert(db, "INSERT INTO sessions (" + column_list(kPushSession) +
                           ", origin_host, origin_path, origin_id, content_sha256) VALUES (" +
                           marks(kPushSession.size() + 4) + ") RETURNING id");
  bind_row(insert, c.session);
  insert.bind(n + 1, origin.host).bind(n + 2, origin.path).bind(n + 3, local_id);
  insert.bind(n + 4, sha.empty() ? std::nullopt : std::optional(sha));  // set once it is known
  insert.step();
  return insert.get_int(0);
}

// The rig's fields of the session, except a note or serial a reviewer corrected centrally.
void update_session(Database& db, const SessionContent& c, const CentralState& state,
                    const PushOrigin& origin, int64_t local_id, const std::string& sha) {
  std::string set;
  std::vector<const PushValue*> values;
  for (std::size_t k = 0; k < kPushSession.size(); ++k) {
    const std::string name = kPushSession[k].name;
    if ((name == "notes" && state.notes_edited) || (name == "sensor" && state.sensor_edited))
      continue;
    set += (set.empty() ? "" : ", ") + name + " = ?";
    values.push_back(&c.session[k]);
  }
  Statement update(db, "UPDATE sessions SET " + set +
                           ", origin_host = ?, origin_path = ?, origin_id = ?, content_sha256 = ? "
                           "WHERE id = ?");
  int index = 1;
  for (const PushValue* v : values) bind_value(update, index++, *v);
  update.bind(index, origin.host).bind(index + 1, origin.path).bind(index + 2, local_id);
  update.bind(index + 3, sha).bind(index + 4, state.id);
  update.run();
}

// A fit stored compactly names the last carrier step it was made from by its id (store.cpp,
// "readings_from"): the rig's id becomes the central one.
std::string central_result(const std::string& result, const std::map<int64_t, int64_t>& step_ids) {
  nlohmann::json j = nlohmann::json::parse(result);
  if (!j.contains("readings_from")) return result;
  auto& from = j.at("readings_from");
  const int64_t last = from.at("last_carrier_step").get<int64_t>();
  if (last == 0) return result;  // imported readings: no steps
  const auto found = step_ids.find(last);
  if (found == step_ids.end())
    throw Error("fit result names step " + std::to_string(last) + ", which the session lacks", 11);
  from["last_carrier_step"] = found->second;
  return j.dump();
}

// One batch of rows handed from the thread that reads the rig's file to the one that writes
// the central store. take() gives the next (empty when the reader finished) or rethrows the
// reader's exception; put() waits while a batch is pending, false once the writer cancelled.
class BatchQueue {
 public:
  bool put(std::vector<PushRow> batch) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !slot_ || cancelled_; });
    if (cancelled_) return false;
    slot_ = std::move(batch);
    changed_.notify_all();
    return true;
  }
  void finish() { close(nullptr); }
  void fail(std::exception_ptr error) { close(std::move(error)); }
  void cancel() {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
    changed_.notify_all();
  }
  std::optional<std::vector<PushRow>> take() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return slot_ || done_; });
    if (slot_) {
      std::optional<std::vector<PushRow>> batch = std::move(slot_);
      slot_.reset();
      changed_.notify_all();
      return batch;
    }
    if (error_) std::rethrow_exception(error_);
    return std::nullopt;
  }

 private:
  void close(std::exception_ptr error) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !slot_ || cancelled_; });  // the last batch taken first
    done_ = true;
    error_ = std::move(error);
    changed_.notify_all();
  }
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::vector<PushRow>> slot_;
  bool done_ = false, cancelled_ = false;
  std::exception_ptr error_;
};

struct Writer {
  Database& db;
  const Database& local;
  int64_t local_id;
  const SessionContent& c;
  CentralState& state;
  PushResult& result;

  // New steps get central ids in the rig's order; those there already keep theirs.
  std::map<int64_t, int64_t> add_steps() {
    std::map<int64_t, int64_t> ids;  // rig id -> central id
    std::vector<const PushRow*> added;
    for (const PushRow& step : c.steps) {
      const auto there = state.steps.find({step[1].s, step[3].s});
      if (there != state.steps.end()) {
        ids[step[0].i] = there->second;
      } else {
        added.push_back(&step);
      }
    }
    const std::vector<int64_t> fresh = new_ids(db, "steps", added.size());
    std::vector<PushRow> rows;
    rows.reserve(added.size());
    for (std::size_t k = 0; k < added.size(); ++k) {
      ids[(*added[k])[0].i] = fresh[k];
      PushRow row = *added[k];
      row[0] = int_value(fresh[k]);
      rows.push_back(std::move(row));
    }
    std::vector<PushColumn> columns = kPushStep;  // with the central id in the first column
    result.rows +=
        insert_rows(db, "steps", "session_id", {int_value(state.id)}, columns, 0, all(rows));
    std::set<int64_t> new_local;
    for (const PushRow* step : added) new_local.insert((*step)[0].i);
    std::vector<PushRow> samples;
    for (const PushRow& sample : c.samples) {
      if (!new_local.contains(sample[0].i)) continue;
      PushRow row = sample;
      row[0] = int_value(ids.at(sample[0].i));
      samples.push_back(std::move(row));
    }
    result.rows += insert_rows(db, "samples", "", {}, kPushSample, 0, all(samples));
    return ids;
  }

  void add_fits(const std::map<int64_t, int64_t>& step_ids) {
    std::vector<PushRow> rows;
    for (const PushRow& fit : c.fits) {
      if (state.fits.contains(fit[0].i)) continue;
      PushRow row = fit;
      row[8].s = central_result(fit[8].s, step_ids);
      if (!row[10].null && row[10].s == "accepted") {
        if (state.has_accepted) {
          row[10] = text_value("candidate");
          row[12] = PushValue{};
          row[13] = PushValue{};
          result.notes.push_back("fit " + std::to_string(fit[0].i) +
                                 ", accepted on the rig, arrives as a candidate: the central "
                                 "store has an accepted fit of the session already");
        }
        state.has_accepted = true;
      }
      rows.push_back(origin_last(std::move(row)));
    }
    result.rows += insert_rows(db, "fits", "session_id", {int_value(state.id)},
                               origin_last(kPushFit, "origin_fit_id"), 0, all(rows));
  }

  void add_events() {
    std::vector<PushRow> rows;
    for (const PushRow& event : c.events)
      if (!state.events.contains(event[0].i)) rows.push_back(origin_last(event));
    result.rows += insert_rows(db, "events", "session_id", {int_value(state.id)},
                               origin_last(kPushEvent, "origin_event_id"), 0, all(rows));
  }

  // A batch of about kBatchBytes at a time; each row into `hash` as it goes by, when given.
  // The rig's file is read in a thread of its own while the server stores the batch before
  // (BatchQueue): the two take about as long, and one after the other they took twice as long.
  // `meanwhile` writes the central store (not the rig's file) while the first batch is read.
  void add_blocks(ContentHash* hash, const std::function<void()>& meanwhile) {
    BatchQueue queue;
    std::jthread reader([&] { read_batches(hash, queue); });
    try {
      meanwhile();
      while (std::optional<std::vector<PushRow>> batch = queue.take())
        result.rows += insert_rows(db, "reading_blocks", "session_id", {int_value(state.id)},
                                   kCentralBlock, 0, all(*batch));
    } catch (...) {
      queue.cancel();  // the reader stops at its next batch; jthread joins it
      throw;
    }
  }

  void read_batches(ContentHash* hash, BatchQueue& queue) {
    try {
      std::vector<PushRow> batch;
      std::size_t bytes = 0;
      // The server waits for the first batch: a small one (four packed blocks) sets it to work
      // sooner, and the batches after it are read while it stores the one before.
      std::size_t enough = kBatchBytes / 8;
      bool open = true;
      visit_blocks(local, local_id, [&](const Statement& row) {
        if (!open) return;
        if (hash) hash->block_row(row);
        batch.push_back(central_block(row));
        bytes += size_of(batch.back());
        if (bytes < enough) return;
        open = queue.put(std::move(batch));
        batch = {};
        bytes = 0;
        enough = kBatchBytes;
      });
      if (open && !batch.empty()) queue.put(std::move(batch));
      queue.finish();
    } catch (...) {
      queue.fail(std::current_exception());
    }
  }

  // The rig's tags made since the session's last push: one made before is there already, or a
  // reviewer removed it there, and it stays removed. (Both times are the rig's clock.)
  void add_tags() {
    Statement tag(db,
                  "INSERT INTO session_tags (session_id, tag, created) VALUES (?, ?, ?) "
                  "ON CONFLICT DO NOTHING");
    for (const PushRow& row : c.tags) {
      if (!state.last_pushed.empty() && row[1].s <= state.last_pushed) continue;
      tag.bind(1, state.id);
      bind_row(tag, row, 2);
      tag.run();
      ++result.rows;
    }
  }
};

void require_sqlite(Store& local) {
  if (local.database().backend() != Backend::kSqlite)
    throw std::invalid_argument("rig push copies from a rig's SQLite file; " +
                                local.database().path().string() + " is a central store");
}

void require_postgres(Store& central) {
  if (central.database().backend() != Backend::kPostgres)
    throw std::invalid_argument("rig push --to takes a postgresql:// URL, not " +
                                central.database().path().string());
}

// The rig's steps hashed (push_verify.cpp), each label held to the rule of every way in
// (label_rule.h) before anything is written: one stored before the rule could not be copied
// whole (PostgreSQL's TEXT holds no NUL).
std::string checked_steps_sha256(const Store& local, int64_t local_id, const std::string& uuid) {
  return steps_sha256(local, local_id, [&](const std::string& label, const std::string& where) {
    if (const auto problem = label_problem(label))
      throw std::invalid_argument("session " + std::to_string(local_id) + " (" + uuid +
                                  ") cannot be pushed: " + where + ": label " + *problem);
  });
}

}  // namespace

std::string_view to_string(PushOutcome outcome) {
  switch (outcome) {
    case PushOutcome::kAdded:
      return "added";
    case PushOutcome::kUpdated:
      return "updated";
    case PushOutcome::kUnchanged:
      return "unchanged";
  }
  return "?";
}

bool pushable(const SessionRecord& session) {
  return session.status == SessionStatus::kCompleted ||
         session.status == SessionStatus::kInterrupted || session.status == SessionStatus::kFailed;
}

std::string session_content_sha256(Store& local, int64_t local_id) {
  ReadSnapshot snapshot(local.database());
  return content_sha256(local.database(), local_id, read_content(local.database(), local_id));
}

struct PushSource::Read {
  Read(Store& store, int64_t id) : local(store), local_id(id), record(checked(store, id)) {}

  static SessionRecord checked(Store& local, int64_t local_id) {
    require_sqlite(local);
    SessionRecord record = local.session(local_id);  // NotFound
    if (!pushable(record))
      throw std::invalid_argument("session " + std::to_string(local_id) + " is " +
                                  std::string(to_string(record.status)) +
                                  ": a push takes finished sessions (completed, interrupted or "
                                  "failed); push it when its run has ended");
    return record;
  }

  Store& local;
  int64_t local_id;
  SessionRecord record;
  // One read transaction on the rig's file for the hash and the copy: the same content.
  ReadSnapshot snapshot{local.database()};
  SessionContent content = read_content(local.database(), local_id);
};

PushSource::PushSource(Store& local, int64_t local_id)
    : read_(std::make_unique<Read>(local, local_id)) {}

PushSource::~PushSource() = default;

PushResult push_session(Store& local, int64_t local_id, Store& central, const PushOrigin& origin) {
  PushSource source(local, local_id);
  return push_session(source, central, origin);
}

PushResult push_session(PushSource& source, Store& central, const PushOrigin& origin) {
  require_postgres(central);
  Store& local = source.read_->local;
  const int64_t local_id = source.read_->local_id;
  const SessionRecord& record = source.read_->record;
  const SessionContent& content = source.read_->content;
  PushResult result;
  result.uuid = record.uuid;
  result.local_id = local_id;

  Database& db = central.database();
  db.execute("SET application_name = 'rig push'");  // names it in pg_stat_activity
  // Each batch is a new statement, planned once; a custom plan (the default for the first five
  // runs of a statement) copies every 1 MB bytea parameter into the plan as a constant. The
  // generic plan leaves them parameters: 25 ms less of a 10^5-reading push (348 -> 323 ms).
  db.execute("SET plan_cache_mode = force_generic_plan");
  Transaction transaction(db);
  Statement lock(db, "SELECT pg_advisory_xact_lock(hashtextextended(?, 0))");
  lock.bind(1, result.uuid);
  lock.step();
  Statement find(db, "SELECT id, content_sha256 FROM sessions WHERE uuid = ?");
  find.bind(1, result.uuid);
  CentralState state;
  ContentHash hash;
  hash_before_blocks(hash, content);
  Writer writer{db, local.database(), local_id, content, state, result};
  std::string rig_steps;
  if (find.step()) {
    state = central_state(db, find.get_int(0), find.get_optional_text(1).value_or(""));
    result.central_id = state.id;
    hash.blocks(local.database(), local_id);
    result.content_sha256 = hash_after_blocks(hash, content);
    if (state.content_sha256 == result.content_sha256) {
      result.outcome = PushOutcome::kUnchanged;
      return result;  // the transaction rolls back: nothing was written
    }
    rig_steps = checked_steps_sha256(local, local_id, result.uuid);
    update_session(db, content, state, origin, local_id, result.content_sha256);
    result.outcome = PushOutcome::kUpdated;
    const auto step_ids = writer.add_steps();
    const auto add_fits = [&] { writer.add_fits(step_ids); };
    if (state.has_blocks) {
      add_fits();
    } else {
      writer.add_blocks(nullptr, add_fits);
    }
  } else {
    rig_steps = checked_steps_sha256(local, local_id, result.uuid);
    state.id = insert_session(db, content, origin, local_id, "");
    result.central_id = state.id;
    result.outcome = PushOutcome::kAdded;
    const auto step_ids = writer.add_steps();
    hash.block_count(local.database(), local_id);
    // The fits go while the first blocks are read: the server stores a fit's 800 kB of
    // cross-validated errors instead of waiting, and the hash is the same in any order.
    writer.add_blocks(&hash, [&] { writer.add_fits(step_ids); });
    result.content_sha256 = hash_after_blocks(hash, content);
    Statement hashed(db, "UPDATE sessions SET content_sha256 = ? WHERE id = ?");
    hashed.bind(1, result.content_sha256).bind(2, state.id);
    hashed.run();
  }
  ++result.rows;
  writer.add_events();
  writer.add_tags();
  Statement event(
      db, "INSERT INTO events (session_id, time, kind, message) VALUES (?, ?, 'pushed', ?)");
  event.bind(1, state.id).bind(2, utc_now_iso8601());
  event.bind(3, std::string(result.outcome == PushOutcome::kAdded ? "added" : "updated") +
                    " from session " + std::to_string(local_id) + " of " + origin.path + " on " +
                    origin.host + " (content " + result.content_sha256.substr(0, 12) + ")");
  event.run();
  // What readers of the central store will get, before it is theirs (push_verify.cpp).
  if (steps_sha256(central, state.id) != rig_steps)
    throw std::runtime_error("push of session " + std::to_string(local_id) + " (" + result.uuid +
                             "): the central copy reads back differently from the rig's; "
                             "nothing was committed");
  transaction.commit();
  return result;
}

}  // namespace rig::db
