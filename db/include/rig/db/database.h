// RAII over the SQLite C API, after SQLiteCpp: a Database owns the sqlite3 handle, a Statement
// owns its sqlite3_stmt, a Transaction rolls back in its destructor unless commit() was called.
// Destructors never throw. Every SQL string of the project lives inside db/.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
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

class Database {
 public:
  // kArchive: read-only, and the file taken as immutable (no locks, no -wal or -shm files), for
  // an archive in a folder nobody may write, where a WAL reader could not create its -shm.
  enum class Mode { kReadWrite, kReadOnly, kArchive };
  // Opens (creating in kReadWrite) the file, turns on WAL and foreign keys, sets a busy
  // timeout so that a reader and a writing run can share the file, and migrates the schema
  // forward to the current version (PRAGMA user_version). Throws DatabaseRefused, before it
  // writes or changes anything, for a file that is not (or cannot become) rig's store.
  explicit Database(const std::filesystem::path& path, Mode mode = Mode::kReadWrite);
  ~Database();
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void execute(std::string_view sql);  // for statements without parameters or results
  int64_t last_insert_rowid() const;
  int schema_version() const;
  const std::filesystem::path& path() const { return path_; }
  sqlite3* handle() const { return db_.get(); }

 private:
  struct Closer {
    void operator()(sqlite3* db) const noexcept;
  };
  std::unique_ptr<sqlite3, Closer> db_;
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
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  bool step();  // true while a row is available; false when done
  void run();   // step() once, expecting no row
  void reset();

  // Columns are 0-based, as in sqlite3_column_*.
  bool is_null(int column) const;
  int64_t get_int(int column) const;
  double get_double(int column) const;
  std::string get_text(int column) const;
  std::optional<int64_t> get_optional_int(int column) const;
  std::optional<double> get_optional_double(int column) const;
  std::optional<std::string> get_optional_text(int column) const;

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* stmt) const noexcept;
  };
  const Database* db_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  std::string sql_;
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
