// The PostgreSQL side of Database and Statement (issue 16), over libpqxx, private to db/.
// The store's SQL is written once, in SQLite's spelling with `?` and `?N` parameters; a
// PgStatement numbers them as `$N` for PostgreSQL. Values travel as text in both directions,
// which PostgreSQL converts by the column's type: doubles are printed with 17 significant
// digits and read back by the server exactly, and the server prints them shortest-exact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rig::db {

// The text of `?`, `?N` parameters as `$N`, outside quoted text and names; SQLite's
// "BEGIN IMMEDIATE" (and DEFERRED, EXCLUSIVE) as "BEGIN": PostgreSQL's writers lock row by row.
std::string postgres_sql(std::string_view sqlite_sql);

// A postgresql:// or postgres:// URL (libpq's connection URI), as `--db` and $RIG_CENTRAL
// take it.
bool is_postgres_location(std::string_view location);

class PgConnection {
 public:
  explicit PgConnection(const std::string& location);  // throws Error when it cannot connect
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Runs one or more statements without parameters (the simple query protocol).
  void execute(std::string_view sql);
  void execute_noexcept(std::string_view sql) noexcept;
  // A statement's result, every row of it (pqxx::result, kept out of this header).
  struct Rows;
  // A parameter's value: text that the server converts by the column's type, or the raw
  // bytes of a bytea (sent in binary: half the bytes of hex, and nothing for the server to
  // parse). Null when `value` is empty.
  struct Param {
    std::optional<std::string> value{};
    bool binary = false;
  };
  // One statement with its parameters.
  std::unique_ptr<Rows> run(const std::string& sql, const std::vector<Param>& params);
  bool in_transaction() const { return in_transaction_; }
  const std::string& location() const { return redacted_; }

 private:
  void track(std::string_view sql);  // in_transaction_ after a statement that succeeded
  [[noreturn]] void fail(const std::exception& e, std::string_view sql);

  struct Session;  // pqxx::connection and its autocommit nontransaction
  std::unique_ptr<Session> session_;
  std::string redacted_;
  bool in_transaction_ = false;
};

class PgStatement {
 public:
  PgStatement(PgConnection& connection, std::string_view sql);
  ~PgStatement();

  void bind(int index, std::optional<std::string> text);  // 1-based
  void bind_blob(int index, std::span<const std::byte> bytes);
  bool step();
  void reset();
  void clear_bindings();

  bool is_null(int column) const;
  int64_t get_int(int column) const;
  double get_double(int column) const;
  std::string get_text(int column) const;
  std::span<const std::byte> get_blob(int column) const;

 private:
  const char* cell(int column) const;

  PgConnection& connection_;
  std::string sqlite_sql_;
  std::string sql_;
  std::vector<PgConnection::Param> params_;
  std::unique_ptr<PgConnection::Rows> result_;
  std::size_t row_ = 0;
  bool executed_ = false;
  mutable std::vector<std::vector<std::byte>> blobs_;  // decoded bytea, by column, per row
};

}  // namespace rig::db
