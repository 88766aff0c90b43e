// The schema and its history. Migrations are append-only: a released one is never edited,
// a change is a new entry. Each runs in its own transaction together with the bump of
// PRAGMA user_version, so a failure leaves the database at the previous version.
#include "migrations.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <optional>
#include <string>
#include <vector>

namespace rig::db {
namespace {

// Version 1: sessions, steps, samples, fits, events (DESIGN.md, "Store").
// STRICT tables (SQLite >= 3.37) refuse a value of the wrong type instead of storing it.
// Fields in nT and angles in degrees; times are UTC ISO-8601 text.
constexpr const char* kSchema1 = R"sql(
CREATE TABLE sessions (
  id            INTEGER PRIMARY KEY,
  created       TEXT NOT NULL,
  updated       TEXT NOT NULL,
  source        TEXT NOT NULL CHECK (source IN ('import', 'run')),
  sensor        TEXT,
  operator      TEXT,
  notes         TEXT,
  source_file   TEXT,
  source_sha256 TEXT CHECK (source_sha256 IS NULL OR length(source_sha256) = 64),
  rig_profile   TEXT,
  procedure     TEXT,
  host          TEXT,
  tool_version  TEXT NOT NULL,
  status        TEXT NOT NULL DEFAULT 'created'
                CHECK (status IN ('created', 'running', 'completed', 'interrupted', 'failed')),
  status_reason TEXT
) STRICT;

-- One attitude of one phase. The three components of a vector are all set or all NULL.
CREATE TABLE steps (
  id             INTEGER PRIMARY KEY,
  session_id     INTEGER NOT NULL REFERENCES sessions(id),
  phase          TEXT NOT NULL CHECK (phase <> ''),
  idx            INTEGER NOT NULL CHECK (idx >= 0),
  label          TEXT NOT NULL CHECK (label <> ''),
  reading_set    TEXT NOT NULL CHECK (reading_set IN ('fit', 'test')),
  cmd_phi_deg    REAL NOT NULL,
  cmd_gamma_deg  REAL NOT NULL,
  cmd_theta_deg  REAL NOT NULL,
  meas_phi_deg   REAL,
  meas_gamma_deg REAL,
  meas_theta_deg REAL,
  mean_x_nt      REAL,
  mean_y_nt      REAL,
  mean_z_nt      REAL,
  std_x_nt       REAL CHECK (std_x_nt >= 0),
  std_y_nt       REAL CHECK (std_y_nt >= 0),
  std_z_nt       REAL CHECK (std_z_nt >= 0),
  total_nt       REAL CHECK (total_nt > 0),
  started        TEXT,
  finished       TEXT,
  status         TEXT NOT NULL DEFAULT 'pending'
                 CHECK (status IN ('pending', 'completed', 'failed')),
  UNIQUE (session_id, phase, label),
  CHECK ((meas_phi_deg IS NULL) = (meas_gamma_deg IS NULL)
         AND (meas_phi_deg IS NULL) = (meas_theta_deg IS NULL)),
  CHECK ((mean_x_nt IS NULL) = (mean_y_nt IS NULL) AND (mean_x_nt IS NULL) = (mean_z_nt IS NULL)),
  CHECK ((std_x_nt IS NULL) = (std_y_nt IS NULL) AND (std_x_nt IS NULL) = (std_z_nt IS NULL))
) STRICT;
-- UNIQUE (session_id, ...) above already indexes steps by session; this one serves plan order.
CREATE INDEX steps_session_idx ON steps(session_id, idx);

-- Raw magnetometer samples of a step; t_s in seconds since the step started.
CREATE TABLE samples (
  id            INTEGER PRIMARY KEY,
  step_id       INTEGER NOT NULL REFERENCES steps(id) ON DELETE CASCADE,
  t_s           REAL NOT NULL,
  x_nt          REAL NOT NULL,
  y_nt          REAL NOT NULL,
  z_nt          REAL NOT NULL,
  temperature_c REAL
) STRICT;
CREATE INDEX samples_step ON samples(step_id);

-- A fit: `result` is the whole FitResult (fit_json.h, lossless); parameters, statistics and
-- summary are copies of parts of it for SQL queries; after_rms_nt (fit set) for `rig sessions`.
CREATE TABLE fits (
  id           INTEGER PRIMARY KEY,
  session_id   INTEGER NOT NULL REFERENCES sessions(id),
  created      TEXT NOT NULL,
  model        TEXT NOT NULL CHECK (model <> ''),
  loss         TEXT NOT NULL CHECK (loss <> ''),
  options      TEXT NOT NULL CHECK (json_valid(options)),
  parameters   TEXT NOT NULL CHECK (json_valid(parameters)),
  statistics   TEXT NOT NULL CHECK (json_valid(statistics)),
  summary      TEXT NOT NULL CHECK (json_valid(summary)),
  result       TEXT NOT NULL CHECK (json_valid(result)),
  after_rms_nt REAL
) STRICT;
CREATE INDEX fits_session ON fits(session_id);

CREATE TABLE events (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  time       TEXT NOT NULL,
  kind       TEXT NOT NULL CHECK (kind <> ''),
  message    TEXT NOT NULL
) STRICT;
CREATE INDEX events_session ON events(session_id);

-- The paired method in one place (Store::reading_pairs and the reading count of
-- Store::sessions): each completed carrier step with a measured mean, joined with the
-- completed reference step of the same label that has a vector or a total.
CREATE VIEW reading_pairs AS
SELECT c.session_id, c.idx, c.label, c.reading_set,
       c.cmd_phi_deg, c.cmd_gamma_deg, c.cmd_theta_deg,
       r.mean_x_nt AS ref_x_nt, r.mean_y_nt AS ref_y_nt, r.mean_z_nt AS ref_z_nt,
       r.total_nt AS ref_total_nt,
       c.mean_x_nt AS meas_x_nt, c.mean_y_nt AS meas_y_nt, c.mean_z_nt AS meas_z_nt,
       c.id AS carrier_step_id
FROM steps AS c
JOIN steps AS r ON r.session_id = c.session_id AND r.phase = 'reference' AND r.label = c.label
WHERE c.phase = 'carrier' AND c.status = 'completed' AND c.mean_x_nt IS NOT NULL
  AND r.status = 'completed' AND (r.mean_x_nt IS NOT NULL OR r.total_nt IS NOT NULL);
)sql";

// Version 2: a step still unstable after its sampling retries is stored marked `unstable`
// and the pairing view says so, so that fits leave it out unless asked (issue 9).
constexpr const char* kSchema2 = R"sql(
ALTER TABLE steps ADD COLUMN unstable INTEGER NOT NULL DEFAULT 0 CHECK (unstable IN (0, 1));
DROP VIEW reading_pairs;
CREATE VIEW reading_pairs AS
SELECT c.session_id, c.idx, c.label, c.reading_set,
       c.cmd_phi_deg, c.cmd_gamma_deg, c.cmd_theta_deg,
       r.mean_x_nt AS ref_x_nt, r.mean_y_nt AS ref_y_nt, r.mean_z_nt AS ref_z_nt,
       r.total_nt AS ref_total_nt,
       c.mean_x_nt AS meas_x_nt, c.mean_y_nt AS meas_y_nt, c.mean_z_nt AS meas_z_nt,
       c.id AS carrier_step_id,
       (c.unstable OR r.unstable) AS unstable
FROM steps AS c
JOIN steps AS r ON r.session_id = c.session_id AND r.phase = 'reference' AND r.label = c.label
WHERE c.phase = 'carrier' AND c.status = 'completed' AND c.mean_x_nt IS NOT NULL
  AND r.status = 'completed' AND (r.mean_x_nt IS NOT NULL OR r.total_nt IS NOT NULL);
)sql";

// Version 3: who is driving a running session (issue 10). One row while a process runs the
// session, taken in a write transaction so that two processes can never both hold it, and
// removed when the run ends. A process that dies leaves its row: the next rig on that host
// sees the pid gone (or reused: process_start differs) and marks the session interrupted.
// heartbeat is refreshed as the run goes, so that another host can tell a stale lease.
constexpr const char* kSchema3 = R"sql(
CREATE TABLE run_leases (
  session_id    INTEGER PRIMARY KEY REFERENCES sessions(id),
  host          TEXT NOT NULL CHECK (host <> ''),
  pid           INTEGER NOT NULL CHECK (pid > 0),
  process_start TEXT NOT NULL,
  acquired      TEXT NOT NULL,
  heartbeat     TEXT NOT NULL
) STRICT;
)sql";

// Version 4: fits are managed (issue 12). A fit is a candidate, rejected by the quality gates
// (with its reasons, a JSON array of sentences), or the session's one accepted fit, recorded
// with who accepted it and when. The partial unique index keeps it one per session.
constexpr const char* kSchema4 = R"sql(
ALTER TABLE fits ADD COLUMN status TEXT NOT NULL DEFAULT 'candidate'
  CHECK (status IN ('candidate', 'accepted', 'rejected'));
ALTER TABLE fits ADD COLUMN reasons TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(reasons));
ALTER TABLE fits ADD COLUMN accepted_by TEXT;
ALTER TABLE fits ADD COLUMN accepted_at TEXT;
CREATE UNIQUE INDEX fits_one_accepted ON fits(session_id) WHERE status = 'accepted';
)sql";

// Version 5: counts kept, not recounted (issue 13). `rig sessions` read every session's steps
// and joined them into pairs to count them: 1.35 s with 10^6 readings stored. Each session
// now carries its counts, so that a list costs O(sessions). Store::add_step and add_steps add
// to them as they insert (an insert trigger would make every insert open a statement journal:
// an import took twice as long with one); an update or a delete of a step, which rig itself
// never makes, recounts the session by trigger, so that the counts survive a hand edit.
constexpr const char* kSchema5 = R"sql(
ALTER TABLE sessions ADD COLUMN step_count INTEGER NOT NULL DEFAULT 0 CHECK (step_count >= 0);
ALTER TABLE sessions ADD COLUMN completed_count INTEGER NOT NULL DEFAULT 0
  CHECK (completed_count >= 0);
ALTER TABLE sessions ADD COLUMN field_count INTEGER NOT NULL DEFAULT 0 CHECK (field_count >= 0);
ALTER TABLE sessions ADD COLUMN pair_count INTEGER NOT NULL DEFAULT 0 CHECK (pair_count >= 0);

CREATE VIEW session_counts AS
SELECT s.id AS session_id,
       (SELECT count(*) FROM steps WHERE session_id = s.id) AS step_count,
       (SELECT count(*) FROM steps WHERE session_id = s.id AND status = 'completed')
         AS completed_count,
       (SELECT count(*) FROM steps WHERE session_id = s.id AND status = 'completed'
          AND (mean_x_nt IS NOT NULL OR total_nt IS NOT NULL)) AS field_count,
       (SELECT count(*) FROM reading_pairs WHERE session_id = s.id) AS pair_count
FROM sessions AS s;

UPDATE sessions SET
  (step_count, completed_count, field_count, pair_count) =
  (SELECT step_count, completed_count, field_count, pair_count FROM session_counts
   WHERE session_id = sessions.id);

CREATE TRIGGER steps_recounted_on_update AFTER UPDATE ON steps
BEGIN
  UPDATE sessions SET
    (step_count, completed_count, field_count, pair_count) =
    (SELECT step_count, completed_count, field_count, pair_count FROM session_counts
     WHERE session_id = sessions.id)
  WHERE id IN (OLD.session_id, NEW.session_id);
END;

-- A fit made from the session's reading pairs keeps no copy of each reading's result (about
-- 206 bytes a reading in `result`): its JSON names the pairs instead ("readings_from"), and
-- the store makes the per-reading results again from them and the correction. Only the
-- cross-validated errors, which would take the refits again, are kept here: 8 bytes a reading,
-- little-endian doubles in the pairs' order, NaN where a reading has none. Fits stored before
-- keep their readings in `result` and read as they did.
ALTER TABLE fits ADD COLUMN cv_after BLOB;

-- A fit names the steps left out as unstable without reading the others.
CREATE INDEX steps_unstable ON steps(session_id, idx) WHERE unstable = 1;

CREATE TRIGGER steps_recounted_on_delete AFTER DELETE ON steps
BEGIN
  UPDATE sessions SET
    (step_count, completed_count, field_count, pair_count) =
    (SELECT step_count, completed_count, field_count, pair_count FROM session_counts
     WHERE session_id = sessions.id)
  WHERE id = OLD.session_id;
END;
)sql";

// Version 6: imported readings stored compactly (issue 13). An import stored two step rows a
// reading (a reference and a carrier, with three indexes over them): 2.4 s for 10^5 readings,
// and a fit joined them back into pairs. A block of up to 1024 readings is now one row; the
// layout is that of reading_blocks.h (labels joined by newlines, a set character each, and
// little-endian doubles). rig shows each imported reading as the two steps it was before, and
// keeps the session's counts as it did. Runs still store steps; a session has one or the other.
// Sessions imported before keep their steps and read as they did.
constexpr const char* kSchema6 = R"sql(
CREATE TABLE reading_blocks (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  first_idx  INTEGER NOT NULL CHECK (first_idx >= 0),
  count      INTEGER NOT NULL CHECK (count > 0),
  reference  TEXT NOT NULL CHECK (reference IN ('vector', 'total')),
  labels     TEXT NOT NULL CHECK (length(labels) - length(replace(labels, char(10), ''))
                                  = count - 1),
  sets       TEXT NOT NULL CHECK (length(sets) = count AND sets NOT GLOB '*[^ft]*'),
  fields     BLOB NOT NULL CHECK (length(fields) =
                                  count * 8 * (CASE reference WHEN 'vector' THEN 9 ELSE 7 END)),
  UNIQUE (session_id, first_idx)
) STRICT;

DROP VIEW session_counts;
CREATE VIEW session_counts AS
SELECT s.id AS session_id,
       (SELECT count(*) FROM steps WHERE session_id = s.id)
         + 2 * (SELECT coalesce(sum(count), 0) FROM reading_blocks WHERE session_id = s.id)
         AS step_count,
       (SELECT count(*) FROM steps WHERE session_id = s.id AND status = 'completed')
         + 2 * (SELECT coalesce(sum(count), 0) FROM reading_blocks WHERE session_id = s.id)
         AS completed_count,
       (SELECT count(*) FROM steps WHERE session_id = s.id AND status = 'completed'
          AND (mean_x_nt IS NOT NULL OR total_nt IS NOT NULL))
         + 2 * (SELECT coalesce(sum(count), 0) FROM reading_blocks WHERE session_id = s.id)
         AS field_count,
       (SELECT count(*) FROM reading_pairs WHERE session_id = s.id)
         + (SELECT coalesce(sum(count), 0) FROM reading_blocks WHERE session_id = s.id)
         AS pair_count
FROM sessions AS s;

CREATE TRIGGER reading_blocks_recounted_on_delete AFTER DELETE ON reading_blocks
BEGIN
  UPDATE sessions SET
    (step_count, completed_count, field_count, pair_count) =
    (SELECT step_count, completed_count, field_count, pair_count FROM session_counts
     WHERE session_id = sessions.id)
  WHERE id = OLD.session_id;
END;
)sql";

// Version 7: tags on sessions (issue 14: rig tag, rig serve). A tag is a short name a person
// gives a session ("golden", "rework"), one row per tag, so that a list can filter on it by
// index. Deleting a session deletes its tags (Store::delete_session deletes them anyway).
constexpr const char* kSchema7 = R"sql(
CREATE TABLE session_tags (
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  tag        TEXT NOT NULL CHECK (length(tag) BETWEEN 1 AND 64),
  created    TEXT NOT NULL,
  PRIMARY KEY (session_id, tag)
) STRICT, WITHOUT ROWID;
CREATE INDEX session_tags_tag ON session_tags(tag, session_id);
)sql";

// Version 8: the central store (issue 16). A session carries a UUID that finds it in any store,
// made when it is created and here for the sessions before (random, version 4). A session
// pushed to the central store keeps where it came from (origin_host, origin_path, origin_id)
// and the SHA-256 of what was pushed (content_sha256): columns the rig's own file leaves NULL,
// there so that one SQL text serves both stores.
constexpr const char* kSchema8 = R"sql(
ALTER TABLE sessions ADD COLUMN uuid TEXT CHECK (uuid IS NULL OR length(uuid) = 36);
UPDATE sessions SET uuid =
  lower(hex(randomblob(4))) || '-' || lower(hex(randomblob(2))) || '-4' ||
  substr(lower(hex(randomblob(2))), 2) || '-' || substr('89ab', 1 + abs(random() % 4), 1) ||
  substr(lower(hex(randomblob(2))), 2) || '-' || lower(hex(randomblob(6)));
CREATE UNIQUE INDEX sessions_uuid ON sessions(uuid);
ALTER TABLE sessions ADD COLUMN origin_host TEXT;
ALTER TABLE sessions ADD COLUMN origin_path TEXT;
ALTER TABLE sessions ADD COLUMN origin_id INTEGER;
ALTER TABLE sessions ADD COLUMN content_sha256 TEXT
  CHECK (content_sha256 IS NULL OR length(content_sha256) = 64);
)sql";

// Version 9: how a block's fields are encoded (issue 16). The central store packs a pushed
// block's doubles losslessly ('decimal', db/src/packed_fields.h): 2.5 times fewer bytes for the
// server to store. A rig's file keeps the documented doubles ('f64', which the length CHECK of
// v6 requires), readable with Python's struct or numpy as they are; the column is here so that
// one SQL text reads blocks from both stores.
constexpr const char* kSchema9 = R"sql(
ALTER TABLE reading_blocks ADD COLUMN encoding TEXT NOT NULL DEFAULT 'f64'
  CHECK (encoding = 'f64');
)sql";

// Version 10: session ids are never given again (issue 24). With INTEGER PRIMARY KEY alone,
// SQLite gave the id of a deleted newest session to the next one: a page left open on it, a
// script, or the central store's origin id then named another session. AUTOINCREMENT keeps the
// highest id ever given (sqlite_sequence). SQLite cannot add it to a table, so the table is
// made again, as its "other kinds of table schema changes" say (lang_altertable.html), with
// foreign keys off and the rename leaving the triggers and views that name `sessions` as they
// are (migrate() sees to both); its columns are those of v1, v5 and v8, in that order.
constexpr const char* kSchema10 = R"sql(
CREATE TABLE sessions_v10 (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  created       TEXT NOT NULL,
  updated       TEXT NOT NULL,
  source        TEXT NOT NULL CHECK (source IN ('import', 'run')),
  sensor        TEXT,
  operator      TEXT,
  notes         TEXT,
  source_file   TEXT,
  source_sha256 TEXT CHECK (source_sha256 IS NULL OR length(source_sha256) = 64),
  rig_profile   TEXT,
  procedure     TEXT,
  host          TEXT,
  tool_version  TEXT NOT NULL,
  status        TEXT NOT NULL DEFAULT 'created'
                CHECK (status IN ('created', 'running', 'completed', 'interrupted', 'failed')),
  status_reason TEXT,
  step_count      INTEGER NOT NULL DEFAULT 0 CHECK (step_count >= 0),
  completed_count INTEGER NOT NULL DEFAULT 0 CHECK (completed_count >= 0),
  field_count     INTEGER NOT NULL DEFAULT 0 CHECK (field_count >= 0),
  pair_count      INTEGER NOT NULL DEFAULT 0 CHECK (pair_count >= 0),
  uuid           TEXT CHECK (uuid IS NULL OR length(uuid) = 36),
  origin_host    TEXT,
  origin_path    TEXT,
  origin_id      INTEGER,
  content_sha256 TEXT CHECK (content_sha256 IS NULL OR length(content_sha256) = 64)
) STRICT;
INSERT INTO sessions_v10 (id, created, updated, source, sensor, operator, notes, source_file,
  source_sha256, rig_profile, procedure, host, tool_version, status, status_reason, step_count,
  completed_count, field_count, pair_count, uuid, origin_host, origin_path, origin_id,
  content_sha256)
SELECT id, created, updated, source, sensor, operator, notes, source_file, source_sha256,
  rig_profile, procedure, host, tool_version, status, status_reason, step_count,
  completed_count, field_count, pair_count, uuid, origin_host, origin_path, origin_id,
  content_sha256 FROM sessions;
DROP TABLE sessions;
ALTER TABLE sessions_v10 RENAME TO sessions;
CREATE UNIQUE INDEX sessions_uuid ON sessions(uuid);
)sql";

// Version 11: batches (issue 29). One run of several sensors makes one session per sensor,
// grouped as a batch: which sessions, under which slot of the rig profile, in what order.
// The first member's session holds the run's lease (one run drives the table).
constexpr const char* kSchema11 = R"sql(
CREATE TABLE batches (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  created TEXT NOT NULL,
  host    TEXT
) STRICT;
CREATE TABLE batch_sensors (
  batch_id   INTEGER NOT NULL REFERENCES batches(id),
  position   INTEGER NOT NULL CHECK (position >= 0),
  slot       TEXT NOT NULL CHECK (length(slot) BETWEEN 1 AND 32),
  session_id INTEGER NOT NULL UNIQUE REFERENCES sessions(id) ON DELETE CASCADE,
  PRIMARY KEY (batch_id, position),
  UNIQUE (batch_id, slot)
) STRICT;
)sql";

// Version 12: the reference magnetometer's samples (issue 28), logged through a run beside the
// rig: one row each, without a rowid (the key is the session and the time, UTC microseconds
// since 1970). A row whose x, y and z are NULL says the reference did not answer then: a gap is
// stored as a gap, never filled. Deleted with their session.
constexpr const char* kSchema12 = R"sql(
CREATE TABLE reference_samples (
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  time_us    INTEGER NOT NULL,
  x REAL,
  y REAL,
  z REAL,
  CHECK ((x IS NULL) = (y IS NULL) AND (y IS NULL) = (z IS NULL)),
  PRIMARY KEY (session_id, time_us)
) STRICT, WITHOUT ROWID;
)sql";

// Version 13: blocks of samples taken at a step but not its reading (set_aside_blocks.h): a
// block taken again because it was unstable or not at rest, or one that a "stop now" or a
// fault cut short. Kept beside the steps, never read by a fit; deleted with their session.
constexpr const char* kSchema13 = R"sql(
CREATE TABLE set_aside_blocks (
  id         INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  phase      TEXT NOT NULL CHECK (phase <> ''),
  label      TEXT NOT NULL CHECK (label <> ''),
  attempt    INTEGER NOT NULL CHECK (attempt >= 1),
  reason     TEXT NOT NULL CHECK (reason <> ''),
  taken      TEXT NOT NULL
) STRICT;
CREATE INDEX set_aside_blocks_session ON set_aside_blocks(session_id);
CREATE TABLE set_aside_samples (
  id            INTEGER PRIMARY KEY,
  block_id      INTEGER NOT NULL REFERENCES set_aside_blocks(id) ON DELETE CASCADE,
  t_s           REAL NOT NULL,
  x_nt          REAL NOT NULL,
  y_nt          REAL NOT NULL,
  z_nt          REAL NOT NULL,
  temperature_c REAL
) STRICT;
CREATE INDEX set_aside_samples_block ON set_aside_samples(block_id);
)sql";

// Version 14: a summary of each fit (issue 25): what the session page and the HTML report draw
// from the fit's readings (the density grids' bins, the worst readings, the first page of rows),
// computed once when the fit is stored, so that a page of 10^6 readings does not read them
// again. One versioned blob a fit (rig/app's encoding: the store keeps it opaque), deleted with
// its fit. A fit stored before this version has none: the page reads its readings.
constexpr const char* kSchema14 = R"sql(
CREATE TABLE fit_summaries (
  fit_id  INTEGER PRIMARY KEY REFERENCES fits(id) ON DELETE CASCADE,
  version INTEGER NOT NULL CHECK (version > 0),
  summary BLOB NOT NULL
) STRICT;
)sql";

// Version 15: the chamber's measured air temperature at each step of a run at temperature points
// (issue 31), read as its samples were taken, beside the sensor's own (samples.temperature_c):
// the soak rule held at sampling is checked from what is stored. A row only where a chamber was
// in use; deleted with its step.
constexpr const char* kSchema15 = R"sql(
CREATE TABLE step_chamber (
  step_id INTEGER PRIMARY KEY REFERENCES steps(id) ON DELETE CASCADE,
  air_c   REAL NOT NULL
) STRICT;
)sql";

// Index i holds the migration from version i to i + 1.
constexpr std::array kMigrations = {kSchema1,  kSchema2,  kSchema3,  kSchema4,  kSchema5,
                                    kSchema6,  kSchema7,  kSchema8,  kSchema9,  kSchema10,
                                    kSchema11, kSchema12, kSchema13, kSchema14, kSchema15};

// The migrations that make a table again (from version i): foreign keys off around them, so
// that dropping the old table deletes nothing and checks nothing, then checked before commit.
constexpr bool rebuilds_a_table(int from) { return from == 9; }

// Foreign keys off and the legacy rename (which leaves the triggers and views naming the table
// as they are, for the new table to answer to) while alive; both pragmas work only outside a
// transaction, so this is made before BEGIN.
class TableRebuild {
 public:
  explicit TableRebuild(Database& db) : db_(db) {
    db_.execute("PRAGMA foreign_keys = OFF");
    db_.execute("PRAGMA legacy_alter_table = ON");
  }
  ~TableRebuild() {
    db_.execute_noexcept("PRAGMA legacy_alter_table = OFF");
    db_.execute_noexcept("PRAGMA foreign_keys = ON");
  }
  TableRebuild(const TableRebuild&) = delete;
  TableRebuild& operator=(const TableRebuild&) = delete;

 private:
  Database& db_;
};

int read_version(const Database& db) { return db.schema_version(); }

// Tables and views other than SQLite's own, in name order.
std::vector<std::string> schema_objects(const Database& db) {
  Statement query(db,
                  "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') "
                  "AND name NOT LIKE 'sqlite_%' ORDER BY name");
  std::vector<std::string> names;
  while (query.step()) names.push_back(query.get_text(0));
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 5; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > 5) out += ", ...";
  return out;
}

}  // namespace

int current_schema_version() { return static_cast<int>(kMigrations.size()); }

void refuse_foreign_schema(const Database& db) {
  const int current = current_schema_version();
  const std::string where = db.path().string();
  const int version = read_version(db);
  if (version < 0) {
    throw DatabaseRefused("database " + where + " has schema version " + std::to_string(version) +
                              ", which rig never writes: it is not rig's database, or damaged",
                          SQLITE_ERROR);
  }
  if (version > current) {
    throw DatabaseRefused("database " + where + " has schema version " + std::to_string(version) +
                              ", newer than this rig understands (" + std::to_string(current) +
                              "); use a newer rig",
                          SQLITE_ERROR);
  }
  const auto objects = schema_objects(db);
  if (version == 0 && !objects.empty()) {
    throw DatabaseRefused("database " + where + " is another program's SQLite database (it has " +
                              listed(objects) +
                              " and no rig schema version); rig keeps its own file: give "
                              "another --db",
                          SQLITE_ERROR);
  }
  const bool rigs = std::find(objects.begin(), objects.end(), "sessions") != objects.end() &&
                    std::find(objects.begin(), objects.end(), "steps") != objects.end();
  if (version > 0 && !rigs) {
    throw DatabaseRefused("database " + where + " has schema version " + std::to_string(version) +
                              " but not rig's tables (it has " +
                              (objects.empty() ? std::string("none") : listed(objects)) +
                              "): it is not rig's database",
                          SQLITE_ERROR);
  }
}

void migrate(Database& db, Database::Mode mode) {
  const int current = current_schema_version();
  const std::string where = db.path().string();
  const int version = read_version(db);
  assert(version >= 0 && version <= current);  // refuse_foreign_schema ran on open
  if (version == current) return;
  if (mode != Database::Mode::kReadWrite) {
    throw SchemaNeedsMigration("database " + where + " has schema version " +
                                   std::to_string(version) + " and needs migrating to " +
                                   std::to_string(current) +
                                   ", which a read-only open cannot do; open it read-write once",
                               SQLITE_READONLY);
  }
  while (true) {
    const int expected = read_version(db);
    if (expected >= current) return;
    std::optional<TableRebuild> rebuild;
    if (rebuilds_a_table(expected)) rebuild.emplace(db);
    Transaction transaction(db);
    // Re-read under the write lock: another process may have migrated meanwhile.
    const int at = read_version(db);
    if (at >= current) return;
    if (at != expected) continue;  // with the pragmas of the migration it is at
    db.execute(kMigrations[static_cast<size_t>(at)]);
    if (rebuild) {
      Statement check(db, "PRAGMA foreign_key_check");
      if (check.step())
        throw Error("database " + where + ": migrating to schema version " +
                        std::to_string(at + 1) + " would leave a row of " + check.get_text(0) +
                        " without its " + check.get_text(2) + "; nothing was changed",
                    SQLITE_CONSTRAINT);
    }
    db.execute("PRAGMA user_version = " + std::to_string(at + 1));
    transaction.commit();
  }
}

}  // namespace rig::db
