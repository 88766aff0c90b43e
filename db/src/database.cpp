// RAII over the SQLite C API: Database, Statement, Transaction (and the private WriteScope).
#include "rig/db/database.h"

#include <sqlite3.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>

#include "migrations.h"
#include "pg_connection.h"
#include "write_scope.h"

namespace rig::db {
namespace {

// The connection's message for the last failure, plus the failing SQL or operation.
[[noreturn]] void throw_error(sqlite3* db, int code, std::string_view context) {
  const std::string reason = db ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  std::string message = reason + " (SQLite code " + std::to_string(code) + ")";
  if (!context.empty()) message += " in: " + std::string(context);
  throw Error(message, code, reason);
}

// For pragmas and transaction control, where no parameters are bound.
void exec(sqlite3* db, std::string_view sql) {
  const std::string text(sql);
  const int rc = sqlite3_exec(db, text.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) throw_error(db, rc, sql);
}

// Destructors roll back with this: errors are ignored (the connection rolls back anyway when
// it closes, and a destructor must not throw).
void exec_noexcept(sqlite3* db, const char* sql) noexcept {
  sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
}

// file:PATH?immutable=1, with the characters a URI gives meaning to escaped.
std::string immutable_uri(const std::filesystem::path& path) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      static const char* kHex = "0123456789ABCDEF";
      uri += '%';
      uri += kHex[(static_cast<unsigned char>(c) >> 4) & 0xF];
      uri += kHex[static_cast<unsigned char>(c) & 0xF];
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

// What the path names, before SQLite sees it: SQLite would open '' and ':memory:' as
// temporary databases (a whole run kept nowhere) and block opening a FIFO.
// 17 significant digits: the server reads back exactly the double that was bound.
std::string exact_text(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

void refuse_unusable_path(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (name.empty()) throw DatabaseRefused("no database file given (--db '')", SQLITE_MISUSE);
  if (name == ":memory:" || name.rfind("file:", 0) == 0) {
    throw DatabaseRefused("database '" + name +
                              "' is not a file: rig keeps every reading in a database file; "
                              "give a file path",
                          SQLITE_MISUSE);
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);                     // follows symlinks
  if (ec || status.type() == std::filesystem::file_type::not_found) return;  // SQLite says why
  if (status.type() == std::filesystem::file_type::directory) {
    throw DatabaseRefused("database " + name + " is a directory, not a database file",
                          SQLITE_CANTOPEN);
  }
  if (status.type() != std::filesystem::file_type::regular) {
    throw DatabaseRefused(
        "database " + name + " is not a regular file (a FIFO, socket or device); give a file",
        SQLITE_CANTOPEN);
  }
}

uint32_t big_endian(const unsigned char* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}

}  // namespace

void refuse_empty_or_truncated(const std::filesystem::path& path, bool empty_ok) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || (size == 0 && empty_ok)) return;
  const std::string refused =
      "database " + path.string() + " is not a rig database: " + std::to_string(size) + " bytes";
  if (size == 0)
    throw DatabaseRefused(refused +
                              " (only import, run and demo make a database of an empty "
                              "file); it is left as it is",
                          SQLITE_NOTADB);
  // The file header (sqlite.org/fileformat.html, 1.3): the page size at offset 16, and the
  // database's size in pages at 28, valid when the change counter (24) equals offset 92.
  std::array<unsigned char, 100> header{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  constexpr std::string_view kMagic("SQLite format 3\0", 16);
  const std::string_view head(reinterpret_cast<const char*>(header.data()),
                              static_cast<std::size_t>(in.gcount()));
  if (head.size() < header.size()) {
    if (kMagic.starts_with(head.substr(0, kMagic.size())))
      throw DatabaseRefused(refused + ", cut short inside its SQLite header", SQLITE_CORRUPT);
    return;
  }
  if (!head.starts_with(kMagic)) return;  // the open says it is no SQLite file
  const uint32_t page_size =
      header[16] == 0 && header[17] == 1 ? 65536 : (header[16] << 8 | header[17]);
  const uint32_t pages = big_endian(&header[28]);
  const bool counted = big_endian(&header[24]) == big_endian(&header[92]);
  if (page_size < 512 || size % page_size != 0 ||
      (counted && size < std::uintmax_t{pages} * page_size))
    throw DatabaseRefused(refused + ", where its header says " + std::to_string(pages) +
                              " pages of " + std::to_string(page_size) +
                              ": a copy cut short; nothing was written to it",
                          SQLITE_CORRUPT);
}

// The statements of Database::cached(), by their SQL text.
struct StatementCache {
  struct Entry {
    std::unique_ptr<Statement> statement;
    bool in_use = false;
  };
  std::unordered_map<std::string, Entry> by_sql;
};

// ---- Database ----

struct Database::LockWait {
  std::chrono::milliseconds limit{};
  std::function<void(std::chrono::milliseconds)> waiting;
  std::chrono::steady_clock::time_point since{};
  std::chrono::milliseconds next_told{};
};

int Database::on_busy(void* state, int attempt) noexcept {
  using std::chrono::milliseconds;
  auto& wait = *static_cast<LockWait*>(state);
  const auto now = std::chrono::steady_clock::now();
  if (attempt == 0) {
    wait.since = now;
    wait.next_told = std::chrono::seconds(1);
  }
  const auto waited = std::chrono::duration_cast<milliseconds>(now - wait.since);
  if (waited >= wait.limit) return 0;  // SQLITE_BUSY to the caller
  if (wait.waiting && waited >= wait.next_told) {
    wait.waiting(waited);
    wait.next_told = waited + std::chrono::seconds(5);
  }
  // Soon at first (a short write is done in a millisecond or two), then every 20 ms.
  std::this_thread::sleep_for(
      std::min(milliseconds(attempt < 20 ? 1 + attempt : 20), wait.limit - waited));
  return 1;
}

void Database::set_lock_wait(std::chrono::milliseconds limit,
                             std::function<void(std::chrono::milliseconds)> waiting) {
  if (pg_) return;
  lock_wait_ = std::make_unique<LockWait>();
  lock_wait_->limit = limit;
  lock_wait_->waiting = std::move(waiting);
  sqlite3_busy_handler(db_.get(), &Database::on_busy, lock_wait_.get());
}

void Database::Closer::operator()(sqlite3* db) const noexcept {
  // close_v2 never fails on unfinalized statements: it defers the close until they are gone.
  sqlite3_close_v2(db);
}

bool is_central_location(std::string_view location) { return is_postgres_location(location); }

Database::Database(const std::filesystem::path& path, Mode mode)
    : cache_(std::make_unique<StatementCache>()), path_(path) {
  if (is_central_location(path.native())) {
    pg_ = std::make_unique<PgConnection>(path.native());
    path_ = pg_->location();
    // A reading command cannot change the central store by mistake: the server refuses.
    if (mode != Mode::kReadWrite) execute("SET default_transaction_read_only = on");
    migrate_central(*this, mode);
    return;
  }
  refuse_unusable_path(path);
  const int flags = mode == Mode::kReadWrite  ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                    : mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY
                                              : SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
  const std::string name = mode == Mode::kArchive ? immutable_uri(path) : path.string();
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  db_.reset(raw);  // owned even when the open failed: sqlite3 may allocate the handle anyway
  if (rc != SQLITE_OK) throw_error(db_.get(), rc, "opening database " + path.string());
  sqlite3_extended_result_codes(db_.get(), 1);
  // A run writes while `rig sessions` reads: wait for the other side's lock rather than fail.
  sqlite3_busy_timeout(db_.get(), 5000);
  try {
    exec(db_.get(), "PRAGMA foreign_keys = ON");
    // The first read of the file: where a file that is no database shows.
    (void)schema_version();
  } catch (const Error& e) {
    if ((e.code() & 0xff) == SQLITE_NOTADB) {
      throw DatabaseRefused("database " + path.string() + " is not an SQLite database file",
                            e.code());
    }
    throw Error("database " + path.string() + ": " + e.what(), e.code(), e.reason());
  }
  // Before the journal mode changes: a file that is refused is left exactly as it was.
  refuse_foreign_schema(*this);
  // WAL lets readers proceed while a writer holds its transaction open. Read-only
  // connections cannot change the journal mode; they use whatever the writer set.
  if (mode == Mode::kReadWrite) execute("PRAGMA journal_mode = WAL");
  migrate(*this, mode);
}

Database::~Database() = default;
Database::Database(Database&&) noexcept = default;
Database& Database::operator=(Database&&) noexcept = default;

void Database::execute(std::string_view sql) {
  if (pg_) {
    pg_->execute(sql);
    return;
  }
  exec(db_.get(), sql);
}

void Database::execute_noexcept(const char* sql) noexcept {
  if (pg_) {
    pg_->execute_noexcept(sql);
    return;
  }
  exec_noexcept(db_.get(), sql);
}

bool Database::in_transaction() const {
  return pg_ ? pg_->in_transaction() : sqlite3_get_autocommit(db_.get()) == 0;
}

CachedStatement Database::cached(std::string_view sql) const {
  auto [entry, added] = cache_->by_sql.try_emplace(std::string(sql));
  if (added) {
    try {
      entry->second.statement = std::make_unique<Statement>(*this, sql);
    } catch (...) {
      cache_->by_sql.erase(entry);  // no empty entry left for the next use to find
      throw;
    }
  }
  if (entry->second.in_use) return CachedStatement(std::make_unique<Statement>(*this, sql));
  entry->second.in_use = true;
  return CachedStatement(entry->second.statement.get(), &entry->second.in_use);
}

int64_t Database::last_insert_rowid() const {
  if (pg_) throw std::logic_error("last_insert_rowid on the central store: use RETURNING id");
  return sqlite3_last_insert_rowid(db_.get());
}

int Database::schema_version() const {
  if (pg_) return central_schema_version(*this);
  Statement query(*this, "PRAGMA user_version");
  query.step();
  return static_cast<int>(query.get_int(0));
}

// ---- Statement ----

void Statement::Finalizer::operator()(sqlite3_stmt* stmt) const noexcept { sqlite3_finalize(stmt); }

Statement::Statement(const Database& db, std::string_view sql) : db_(db.handle()), sql_(sql) {
  if (db.central()) {
    pg_ = std::make_unique<PgStatement>(*db.central(), sql);
    return;
  }
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  const int rc =
      sqlite3_prepare_v2(db.handle(), sql_.data(), static_cast<int>(sql_.size()), &raw, &tail);
  stmt_.reset(raw);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  if (!raw) throw Error("empty SQL statement: '" + sql_ + "'", SQLITE_MISUSE);
  // One statement per Statement: a second one after ';' would silently never run.
  for (const char* p = tail; p && p < sql_.data() + sql_.size(); ++p) {
    if (*p != ' ' && *p != '\n' && *p != '\t' && *p != '\r' && *p != ';') {
      throw Error("more than one SQL statement in: " + sql_, SQLITE_MISUSE);
    }
  }
}

Statement::~Statement() = default;
Statement::Statement(Statement&&) noexcept = default;
Statement& Statement::operator=(Statement&&) noexcept = default;

Statement& Statement::bind(int index, int64_t value) {
  if (pg_) {
    pg_->bind(index, std::to_string(value));
    return *this;
  }
  const int rc = sqlite3_bind_int64(stmt_.get(), index, value);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  return *this;
}

Statement& Statement::bind(int index, double value) {
  if (pg_) {
    pg_->bind(index, exact_text(value));
    return *this;
  }
  const int rc = sqlite3_bind_double(stmt_.get(), index, value);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  if (pg_) {
    pg_->bind(index, std::string(value));
    return *this;
  }
  // TRANSIENT: SQLite copies the text, the view need not outlive the binding.
  const int rc = sqlite3_bind_text64(stmt_.get(), index, value.data(), value.size(),
                                     SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  return *this;
}

Statement& Statement::bind_blob(int index, std::span<const std::byte> bytes) {
  if (pg_) {
    pg_->bind_blob(index, bytes);
    return *this;
  }
  const int rc =
      sqlite3_bind_blob64(stmt_.get(), index, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  return *this;
}

Statement& Statement::bind_null(int index) {
  if (pg_) {
    pg_->bind(index, std::nullopt);
    return *this;
  }
  const int rc = sqlite3_bind_null(stmt_.get(), index);
  if (rc != SQLITE_OK) throw_error(db_, rc, sql_);
  return *this;
}

bool Statement::step() {
  if (pg_) return pg_->step();
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // Reset so that the statement can be reused after a failure (e.g. a constraint).
  sqlite3_reset(stmt_.get());
  throw_error(db_, rc, sql_);
}

void Statement::run() {
  if (step()) {
    reset();
    throw Error("statement returned a row where none was expected: " + sql_, SQLITE_MISUSE);
  }
  // Ready for the next set of bindings (bindings are kept).
  reset();
}

void Statement::reset() {
  if (pg_) {
    pg_->reset();
    return;
  }
  sqlite3_reset(stmt_.get());
}

void Statement::clear_bindings() {
  if (pg_) {
    pg_->clear_bindings();
    return;
  }
  sqlite3_clear_bindings(stmt_.get());
}

// ---- CachedStatement ----

CachedStatement::CachedStatement(std::unique_ptr<Statement> own) noexcept
    : statement_(own.get()), own_(std::move(own)) {}

CachedStatement::CachedStatement(CachedStatement&& other) noexcept
    : statement_(other.statement_), in_use_(other.in_use_), own_(std::move(other.own_)) {
  other.statement_ = nullptr;
  other.in_use_ = nullptr;
}

CachedStatement::~CachedStatement() {
  if (!statement_) return;
  statement_->reset();
  statement_->clear_bindings();
  if (in_use_) *in_use_ = false;
}

bool Statement::is_null(int column) const {
  if (pg_) return pg_->is_null(column);
  return sqlite3_column_type(stmt_.get(), column) == SQLITE_NULL;
}

int64_t Statement::get_int(int column) const {
  if (pg_) return pg_->get_int(column);
  return sqlite3_column_int64(stmt_.get(), column);
}

double Statement::get_double(int column) const {
  if (pg_) return pg_->get_double(column);
  return sqlite3_column_double(stmt_.get(), column);
}

std::string Statement::get_text(int column) const {
  if (pg_) return pg_->get_text(column);
  const unsigned char* text = sqlite3_column_text(stmt_.get(), column);
  const int bytes = sqlite3_column_bytes(stmt_.get(), column);  // after _text, as documented
  if (!text) return {};
  return std::string(reinterpret_cast<const char*>(text), static_cast<size_t>(bytes));
}

std::span<const std::byte> Statement::get_blob(int column) const {
  if (pg_) return pg_->get_blob(column);
  const void* bytes = sqlite3_column_blob(stmt_.get(), column);
  const int size = sqlite3_column_bytes(stmt_.get(), column);  // after _blob, as documented
  if (!bytes) return {};
  return {static_cast<const std::byte*>(bytes), static_cast<size_t>(size)};
}

std::optional<int64_t> Statement::get_optional_int(int column) const {
  if (is_null(column)) return std::nullopt;
  return get_int(column);
}

std::optional<double> Statement::get_optional_double(int column) const {
  if (is_null(column)) return std::nullopt;
  return get_double(column);
}

std::optional<std::string> Statement::get_optional_text(int column) const {
  if (is_null(column)) return std::nullopt;
  return get_text(column);
}

// ---- Transaction ----

Transaction::Transaction(Database& db) : db_(db) { db_.execute("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) db_.execute_noexcept("ROLLBACK");
}

void Transaction::commit() {
  db_.execute("COMMIT");  // on failure the transaction stays open and the destructor rolls back
  done_ = true;
}

// ---- WriteScope ----

WriteScope::WriteScope(Database& db) : db_(db) {
  savepoint_ = db.in_transaction();
  // Cached: an import opens one savepoint per step inside its transaction.
  db_.cached(savepoint_ ? "SAVEPOINT rig_write" : "BEGIN IMMEDIATE")->run();
}

WriteScope::~WriteScope() {
  if (done_) return;
  // ROLLBACK TO undoes the savepoint's work but keeps it on the stack; RELEASE pops it.
  if (savepoint_) {
    db_.execute_noexcept("ROLLBACK TO rig_write");
    db_.execute_noexcept("RELEASE rig_write");
  } else {
    db_.execute_noexcept("ROLLBACK");
  }
}

void WriteScope::commit() {
  db_.cached(savepoint_ ? "RELEASE rig_write" : "COMMIT")->run();
  done_ = true;
}

}  // namespace rig::db
