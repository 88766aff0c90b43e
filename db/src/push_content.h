// What rig push copies of a session, and the hash of it (private to db/: push.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/db/database.h"
#include "rig/db/store.h"
#include "sha256.h"

namespace rig::db::pushing {

enum class PushKind { kInt, kReal, kText, kBlob };

struct PushColumn {
  const char* name;
  PushKind kind;
};

struct PushValue {
  bool null = true;
  PushKind kind = PushKind::kInt;
  int64_t i = 0;
  double d = 0;
  std::string s{};
  std::vector<std::byte> b{};
};
using PushRow = std::vector<PushValue>;

// What a push copies, table by table, in the order of the columns below. The first column of
// steps, fits and events is the row's id on the rig (not copied: the central store gives its
// own), and of samples the local step it belongs to.
extern const std::vector<PushColumn> kPushSession;
extern const std::vector<PushColumn> kPushStep;
extern const std::vector<PushColumn> kPushSample;
extern const std::vector<PushColumn> kPushBlock;
extern const std::vector<PushColumn> kPushFit;
extern const std::vector<PushColumn> kPushEvent;
extern const std::vector<PushColumn> kPushTag;

struct SessionContent {
  PushRow session;
  // Not the reading blocks: 10^5 readings are 7 MB, hashed and copied a block at a time
  // (visit_blocks), so that a push touches the memory of one batch, not of the session.
  std::vector<PushRow> steps, samples, fits, events, tags;
};

// A rig's block as the central store keeps it: kPushBlock's columns with the doubles packed
// (packed_fields.h), then the encoding, 'decimal'. `row` is a row of visit_blocks().
extern const std::vector<PushColumn> kCentralBlock;
PushRow central_block(const Statement& row);

PushValue int_value(int64_t i);
PushValue text_value(std::string s);
PushValue blob_value(std::vector<std::byte> b);

std::string column_list(const std::vector<PushColumn>& columns, std::size_t from = 0);
PushRow read_row(const Statement& s, const std::vector<PushColumn>& columns);
// Everything of the session but its reading blocks (SessionContent).
SessionContent read_content(Database& db, int64_t id);
// The session's reading blocks in order, each as a row of kPushBlock's columns (none is null).
void visit_blocks(const Database& db, int64_t id,
                  const std::function<void(const Statement&)>& visit);

// A read transaction on the rig's file: the session is read as of one moment, while a run
// may be writing another (WAL); it writes nothing, so it never waits for the writer.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(Database& db) : db_(db) {
    // The rig's file is read once, front to back: mapped, SQLite reads its pages in place
    // instead of 2000 pread calls for 10^5 readings (a file rig never shrinks: no VACUUM).
    db_.execute("PRAGMA mmap_size = 1073741824");
    db_.execute("BEGIN DEFERRED");
  }
  ~ReadSnapshot() { db_.execute_noexcept("COMMIT"); }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  Database& db_;
};

// ---- the content hash: every value with its kind and length, table by table ----

// Each piece goes to the digest as it is: the session's 10^5 readings are not copied for it.
class ContentHash {
 public:
  void u64(uint64_t v) {
    char bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xff);
    sha_.update({bytes, 8});
  }
  void tag(char c) { sha_.update({&c, 1}); }
  void bytes(std::string_view b) {
    u64(b.size());
    sha_.update(b);
  }
  // The session's reading blocks, read one row at a time: as rows() would hash them. Their
  // count first, then each row: block_row() as a push copies it, or blocks() on its own.
  void block_count(const Database& db, int64_t id) {
    sha_.update("reading_blocks");
    Statement count(db, "SELECT count(*) FROM reading_blocks WHERE session_id = ?");
    count.bind(1, id);
    count.step();
    u64(static_cast<uint64_t>(count.get_int(0)));
  }
  void block_row(const Statement& row) {
    tag('i');
    u64(static_cast<uint64_t>(row.get_int(0)));
    tag('i');
    u64(static_cast<uint64_t>(row.get_int(1)));
    for (int text = 2; text <= 4; ++text) {
      tag('t');
      bytes(row.get_text(text));
    }
    const auto fields = row.get_blob(5);
    tag('b');
    bytes({reinterpret_cast<const char*>(fields.data()), fields.size()});
  }
  void blocks(const Database& db, int64_t id) {
    block_count(db, id);
    visit_blocks(db, id, [this](const Statement& row) { block_row(row); });
  }
  void rows(std::string_view table, const std::vector<PushRow>& rows) {
    sha_.update(table);
    u64(rows.size());
    for (const PushRow& row : rows)
      for (const PushValue& v : row) value(v);
  }
  std::string hex() { return sha_.hex(); }

 private:
  void value(const PushValue& v) {
    if (v.null) return tag('n');
    switch (v.kind) {
      case PushKind::kInt:
        tag('i');
        u64(static_cast<uint64_t>(v.i));
        break;
      case PushKind::kReal:
        tag('r');
        u64(std::bit_cast<uint64_t>(v.d));
        break;
      case PushKind::kText:
        tag('t');
        bytes(v.s);
        break;
      case PushKind::kBlob:
        tag('b');
        bytes({reinterpret_cast<const char*>(v.b.data()), v.b.size()});
        break;
    }
  }
  Sha256 sha_;
};

// The hash in two halves, around the reading blocks: a push of a new session hashes them as it
// copies them, in one pass over the rig's file instead of two.
void hash_before_blocks(ContentHash& hash, const SessionContent& c);
std::string hash_after_blocks(ContentHash& hash, const SessionContent& c);
std::string content_sha256(const Database& db, int64_t id, const SessionContent& c);

// The session's steps as a reader of either store gets them (an import's readings as
// Store::reading_pairs gives them, a run's steps as Store::visit_steps), ids left out, hashed:
// the same on the rig and centrally when the copy is whole. `each` sees every label first,
// with where it is ("step 3 of phase carrier"), and may throw.
using LabelCheck = std::function<void(const std::string& label, const std::string& where)>;
std::string steps_sha256(const Store& store, int64_t session_id, const LabelCheck& each = {});

}  // namespace rig::db::pushing
