#include "pg_connection.h"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <pqxx/pqxx>

#include "rig/db/database.h"

namespace rig::db {

namespace {

constexpr int kPgErrorCode = 1;  // SQLITE_ERROR: db::Error carries a code; PostgreSQL's is text

bool starts_with_word(std::string_view sql, std::string_view word) {
  const auto first = sql.find_first_not_of(" \t\n");
  if (first == std::string_view::npos) return false;
  sql.remove_prefix(first);
  if (sql.size() < word.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(sql[i])) != word[i]) return false;
  return sql.size() == word.size() || !std::isalnum(static_cast<unsigned char>(sql[word.size()]));
}

}  // namespace

struct PgConnection::Rows {
  pqxx::result result;
};

// BEGIN and COMMIT are sent as SQL through the autocommit nontransaction: the store's own
// Transaction and WriteScope decide, for both backends alike.
struct PgConnection::Session {
  explicit Session(const std::string& location) : connection(location) {}
  pqxx::connection connection;
  std::unique_ptr<pqxx::nontransaction> work;
};

std::string postgres_sql(std::string_view sql) {
  // SQLite's kinds of BEGIN; PostgreSQL's own (BEGIN ISOLATION LEVEL ...) pass as they are.
  for (const char* kind : {"BEGIN IMMEDIATE", "BEGIN DEFERRED", "BEGIN EXCLUSIVE"})
    if (sql == kind) return "BEGIN";
  std::string out;
  out.reserve(sql.size() + 16);
  int next = 1;  // SQLite: a bare ? is one more than the largest number so far
  char quote = 0;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (quote) {
      out += c;
      if (c == quote) quote = 0;  // a doubled quote closes and reopens: the same text
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
      out += c;
      continue;
    }
    if (c != '?') {
      out += c;
      continue;
    }
    std::size_t j = i + 1;
    int number = 0;
    while (j < sql.size() && std::isdigit(static_cast<unsigned char>(sql[j])))
      number = number * 10 + (sql[j++] - '0');
    if (j == i + 1) number = next;
    next = std::max(next, number + 1);
    out += '$' + std::to_string(number);
    i = j - 1;
  }
  return out;
}

bool is_postgres_location(std::string_view location) {
  return location.starts_with("postgresql://") || location.starts_with("postgres://");
}

std::string redacted_location(std::string_view location) {
  std::string text(location);
  const auto scheme = text.find("://");
  if (scheme == std::string::npos) return text;
  const auto at = text.find('@', scheme + 3);
  const auto slash = text.find('/', scheme + 3);
  if (at == std::string::npos || (slash != std::string::npos && slash < at)) return text;
  const auto colon = text.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return text;
  return text.substr(0, colon + 1) + "***" + text.substr(at);
}

PgConnection::PgConnection(const std::string& location) : redacted_(redacted_location(location)) {
  try {
    session_ = std::make_unique<Session>(location);
    session_->work = std::make_unique<pqxx::nontransaction>(session_->connection);
    // Text we read back is UTF-8 whatever the server's default; times are ours (UTC text).
    session_->work->exec("SET client_encoding = 'UTF8'");
  } catch (const std::exception& e) {
    std::string reason = e.what();
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    // Not the user's input to fix but a server to reach: a failure (exit 1), not a refusal.
    const std::string message = "cannot connect to the central store " + redacted_ + ": " + reason;
    throw Error(message, kPgErrorCode, message);
  }
}

PgConnection::~PgConnection() = default;

void PgConnection::track(std::string_view sql) {
  if (starts_with_word(sql, "BEGIN")) in_transaction_ = true;
  if (starts_with_word(sql, "COMMIT") || starts_with_word(sql, "END")) in_transaction_ = false;
  if (starts_with_word(sql, "ROLLBACK") && sql.find(" TO ") == std::string_view::npos)
    in_transaction_ = false;
}

void PgConnection::fail(const std::exception& e, std::string_view sql) {
  // pqxx marks its transaction object broken after a failure; a new one carries on (the
  // server's transaction, if any, is aborted until the caller rolls back).
  try {
    session_->work.reset();
    session_->work = std::make_unique<pqxx::nontransaction>(session_->connection);
  } catch (const std::exception&) {
    session_->work.reset();
  }
  std::string reason = e.what();
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  std::string message = reason + " (PostgreSQL)";
  if (const auto* sql_error = dynamic_cast<const pqxx::sql_error*>(&e))
    message += " [" + sql_error->sqlstate() + "]";
  message += " in: " + std::string(sql);
  throw Error(message, kPgErrorCode, reason);
}

void PgConnection::execute(std::string_view sql) {
  const std::string text = postgres_sql(sql);
  if (!session_->work) throw Error("the connection to " + redacted_ + " was lost", kPgErrorCode);
  try {
    session_->work->exec(text);
  } catch (const std::exception& e) {
    fail(e, text);
  }
  track(text);
}

void PgConnection::execute_noexcept(std::string_view sql) noexcept {
  try {
    execute(sql);
  } catch (const std::exception&) {
    // A rollback in a destructor: the server rolls back anyway when the connection closes.
  }
}

// pqxx 6.4 (Debian 12's) has one way to send a parameter list of a length known only at run
// time with some parameters in binary: the parameterized invocation, which it marks deprecated
// in favour of the variadic exec_params (binary, but of a length fixed at compile time).
// pqxx 7's pqxx::params replaces both; until then, this one use.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
std::unique_ptr<PgConnection::Rows> PgConnection::run(const std::string& sql,
                                                      const std::vector<Param>& params) {
  if (!session_->work) throw Error("the connection to " + redacted_ + " was lost", kPgErrorCode);
  std::unique_ptr<Rows> result;
  try {
    auto invocation = session_->work->parameterized(sql);
    for (const Param& p : params) {
      if (!p.value) {
        invocation();
      } else if (p.binary) {
        invocation(pqxx::binarystring(p.value->data(), p.value->size()));
      } else {
        invocation(*p.value);
      }
    }
    result = std::make_unique<Rows>(Rows{invocation.exec()});
  } catch (const std::exception& e) {
    fail(e, sql);
  }
  track(sql);
  return result;
}
#pragma GCC diagnostic pop

// ---- PgStatement ----

PgStatement::PgStatement(PgConnection& connection, std::string_view sql)
    : connection_(connection), sqlite_sql_(sql), sql_(postgres_sql(sql)) {}

PgStatement::~PgStatement() = default;

void PgStatement::bind(int index, std::optional<std::string> text) {
  if (index < 1) throw Error("parameter index " + std::to_string(index) + " in: " + sql_, 25);
  if (params_.size() < static_cast<std::size_t>(index)) params_.resize(index);
  params_[index - 1] = {std::move(text), false};
}

void PgStatement::bind_blob(int index, std::span<const std::byte> bytes) {
  bind(index, std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  params_[index - 1].binary = true;
}

bool PgStatement::step() {
  if (!executed_) {
    result_ = connection_.run(sql_, params_);
    executed_ = true;
    row_ = 0;
  } else {
    ++row_;
  }
  blobs_.clear();
  return row_ < result_->result.size();
}

void PgStatement::reset() {
  executed_ = false;
  result_.reset();
  blobs_.clear();
}

void PgStatement::clear_bindings() {
  for (auto& p : params_) p = {};
}

const char* PgStatement::cell(int column) const {
  if (!result_ || row_ >= result_->result.size())
    throw Error("no row to read in: " + sql_, 21);  // SQLITE_MISUSE
  return result_->result[static_cast<pqxx::result::size_type>(row_)][column].c_str();
}

bool PgStatement::is_null(int column) const {
  if (!result_ || row_ >= result_->result.size()) throw Error("no row to read in: " + sql_, 21);
  return result_->result[static_cast<pqxx::result::size_type>(row_)][column].is_null();
}

int64_t PgStatement::get_int(int column) const {
  if (is_null(column)) return 0;  // as sqlite3_column_int64 reads NULL
  const std::string_view text = cell(column);
  if (text == "t") return 1;  // a boolean expression
  if (text == "f") return 0;
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc() && end == text.data() + text.size()) return value;
  return static_cast<int64_t>(std::strtod(std::string(text).c_str(), nullptr));  // numeric
}

double PgStatement::get_double(int column) const {
  if (is_null(column)) return 0;
  return std::strtod(cell(column), nullptr);  // also "Infinity", "-Infinity", "NaN"
}

std::string PgStatement::get_text(int column) const {
  if (is_null(column)) return {};
  const auto field = result_->result[static_cast<pqxx::result::size_type>(row_)][column];
  return std::string(field.c_str(), field.size());
}

std::span<const std::byte> PgStatement::get_blob(int column) const {
  if (is_null(column)) return {};
  if (blobs_.size() <= static_cast<std::size_t>(column)) blobs_.resize(column + 1);
  auto& bytes = blobs_[column];
  const pqxx::binarystring decoded(
      result_->result[static_cast<pqxx::result::size_type>(row_)][column]);
  bytes.resize(decoded.size());
  std::memcpy(bytes.data(), decoded.data(), decoded.size());
  return bytes;
}

}  // namespace rig::db
