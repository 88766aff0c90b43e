// RAII over the SQLite C API, after SQLiteCpp: a Database owns the sqlite3 handle, a Statement
// owns its sqlite3_stmt, a Transaction rolls back in its destructor unless commit() was called.
// Destructors never throw. Every SQL string of the project lives inside db/.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace rig::db {

// A SQLite failure: carries the result code and the statement or operation that failed.
class Error : public std::runtime_error {
 public:
  Error(const std::string& what, int code, std::string reason = {})
      : std::runtime_error(what), code_(code), reason_(reason.empty() ? what : std::move(reason)) {}
  int code() const { return code_; }
  // What went wrong, for the user: SQLite's message without the statement that failed.
  const std::string& reason() const { return reason_; }

 private:
  int code_;
  std::string reason_;
};

// A file the user named that rig will not use as its store: no path, an in-memory name, a
// directory, FIFO or device, a file that is no SQLite database, another program's database, or
// a schema version rig does not write. The user's to fix (exit 2); nothing was written to it.
class DatabaseRefused : public Error {
 public:
  using Error::Error;
};

// Issue 24: SQLite takes an empty file for an empty database (a reading command then made it
// a 90 KB store) and a file cut short for one that reads until the page it lacks. Throws
// DatabaseRefused ("not a rig database: 0 bytes") for a regular file at `path` that is empty,
// unless `empty_ok` (import, run and demo make a database of it), or shorter than its SQLite
// header says. Anything else (missing, no SQLite file at all) is left to the open to refuse.
void refuse_empty_or_truncated(const std::filesystem::path& path, bool empty_ok);

class Statement;
class CachedStatement;
struct StatementCache;
class PgConnection;
class PgStatement;

// Where a store lives: an SQLite file on the rig, or the lab's central PostgreSQL server.
enum class Backend { kSqlite, kPostgres };

// A postgresql:// or postgres:// URL: the central store (`rig --db`, `rig push --to`).
bool is_central_location(std::string_view location);
// The location with any password replaced by "***", for messages and records.
std::string redacted_location(std::string_view location);

// A read-only open of a database whose schema is older than this rig's: it must be opened
// read-write once to be migrated forward.
class SchemaNeedsMigration : public Error {
 public:
  using Error::Error;
};

class Database {
 public:
  // kArchive: read-only, and the file taken as immutable (no locks, no -wal or -shm files), for
  // an archive in a folder nobody may write, where a WAL reader could not create its -shm.
  enum class Mode { kReadWrite, kReadOnly, kArchive };
  // Opens (creating in kReadWrite) the file, turns on WAL and foreign keys, sets a busy
  // timeout so that a reader and a writing run can share the file, and migrates the schema
  // forward to the current version (PRAGMA user_version). Throws DatabaseRefused, before it
  // writes or changes anything, for a file that is not (or cannot become) rig's store.
  // A postgresql:// URL connects to the central store instead, creating or migrating its
  // schema to the same version (kReadOnly: a read-only session, which refuses writes).
  explicit Database(const std::filesystem::path& path, Mode mode = Mode::kReadWrite);
  ~Database();
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void execute(std::string_view sql);  // for statements without parameters or results
  // The statement for `sql`, prepared on its first use and kept for the life of the
  // connection: for what runs per step or per reading, where preparing costs more than the
  // statement itself (an import spent two thirds of its time in sqlite3_prepare_v2). The use
  // resets it and clears its bindings when it goes out of scope. A nested use of the same SQL
  // while the first is still open gets a statement prepared for it alone.
  CachedStatement cached(std::string_view sql) const;
  int64_t last_insert_rowid() const;  // SQLite only; the store's inserts say RETURNING id
  int schema_version() const;
  // The file, or the central store's URL with its password hidden: for messages.
  const std::filesystem::path& path() const { return path_; }
  sqlite3* handle() const { return db_.get(); }  // null for the central store
  Backend backend() const { return pg_ ? Backend::kPostgres : Backend::kSqlite; }
  bool in_transaction() const;
  void execute_noexcept(const char* sql) noexcept;  // for rollbacks in destructors
  PgConnection* central() const { return pg_.get(); }
  // How long a write waits for another connection's write lock (SQLite; the central store's
  // server queues writers itself), and what it is told meanwhile: after a second, then every
  // 5 s, on the waiting thread (`waiting` must not throw). Default: 5 s, told nothing. A run's
  // commits wait as long as its procedure allows (issue 24: a `rig import` suspended with
  // Ctrl-Z failed a run after 5 s).
  void set_lock_wait(std::chrono::milliseconds limit,
                     std::function<void(std::chrono::milliseconds waited)> waiting = {});

 private:
  struct Closer {
    void operator()(sqlite3* db) const noexcept;
  };
  struct LockWait;
  static int on_busy(void* wait, int attempt) noexcept;
  // Before db_: destroyed after it, which close_v2 allows (the close waits for the last
  // statement), and so that a moved-from Database drops its statements with its handle.
  std::unique_ptr<StatementCache> cache_;
  // Where on_busy keeps its count: it stays put when the Database is moved; outlives db_.
  std::unique_ptr<LockWait> lock_wait_;
  std::unique_ptr<sqlite3, Closer> db_;
  std::unique_ptr<PgConnection> pg_;
  std::filesystem::path path_;
};

class Statement {
 public:
  Statement(const Database& db, std::string_view sql);
  ~Statement();
  Statement(Statement&&) noexcept;
  Statement& operator=(Statement&&) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in sqlite3_bind_*.
  Statement& bind(int index, int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind_null(int index);
  Statement& bind_blob(int index, std::span<const std::byte> bytes);
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  bool step();  // true while a row is available; false when done
  void run();   // step() once, expecting no row
  void reset();
  void clear_bindings();  // every parameter back to NULL

  // Columns are 0-based, as in sqlite3_column_*.
  bool is_null(int column) const;
  int64_t get_int(int column) const;
  double get_double(int column) const;
  std::string get_text(int column) const;
  std::optional<int64_t> get_optional_int(int column) const;
  std::optional<double> get_optional_double(int column) const;
  std::optional<std::string> get_optional_text(int column) const;
  // The column's bytes, valid until the next step(), reset() or get_ of that column.
  std::span<const std::byte> get_blob(int column) const;

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* stmt) const noexcept;
  };
  sqlite3* db_;  // the connection's handle: it stays put when its Database is moved
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  std::unique_ptr<PgStatement> pg_;  // instead of stmt_, on the central store
  std::string sql_;
};

// A use of a statement from Database::cached(): reset, with its bindings cleared, on
// destruction, so that the next use starts clean and no read transaction is held open.
class CachedStatement {
 public:
  CachedStatement(Statement* cached, bool* in_use) noexcept : statement_(cached), in_use_(in_use) {}
  explicit CachedStatement(std::unique_ptr<Statement> own) noexcept;
  ~CachedStatement();
  CachedStatement(const CachedStatement&) = delete;
  CachedStatement& operator=(const CachedStatement&) = delete;
  CachedStatement(CachedStatement&& other) noexcept;
  CachedStatement& operator=(CachedStatement&&) = delete;

  Statement& operator*() const noexcept { return *statement_; }
  Statement* operator->() const noexcept { return statement_; }

 private:
  Statement* statement_;
  bool* in_use_ = nullptr;            // the cache's flag for a cached statement
  std::unique_ptr<Statement> own_{};  // a statement prepared for a nested use
};

class Transaction {
 public:
  explicit Transaction(Database& db);  // BEGIN IMMEDIATE: the writer takes the lock up front
  ~Transaction();                      // ROLLBACK unless committed; never throws
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace rig::db
