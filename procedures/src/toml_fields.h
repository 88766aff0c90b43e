// Strict, forgiving-of-nothing reading of a procedure's TOML tables that keeps going after a
// problem: every unknown key, wrong type or missing key is recorded with its line, so that one
// `rig validate` shows them all. Readers return nullopt for a value they could not take.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "rig/procedures/procedure.h"

namespace rig::procedures::internal {

class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(int line, std::string message) { list_.push_back({file_, line, std::move(message)}); }
  bool empty() const noexcept { return list_.empty(); }
  const std::string& file() const noexcept { return file_; }
  const std::vector<Diagnostic>& list() const noexcept { return list_; }
  void throw_if_any() const {
    if (!list_.empty()) throw ProcedureError(list_);
  }

 private:
  std::string file_;
  std::vector<Diagnostic> list_;
};

int line_of(const toml::node& node);

// One table of the file. Every key read through it counts as known; finish() reports the rest.
class Fields {
 public:
  Fields(const toml::table& table, std::string path, Problems& problems)
      : table_(&table), path_(std::move(path)), problems_(&problems) {}

  int line() const { return line_of(*table_); }
  int key_line(std::string_view key) const;
  bool has(std::string_view key) const { return table_->contains(key); }
  std::string full(std::string_view key) const;
  void error(std::string_view key, const std::string& message) const;  // "'path.key' message"

  std::optional<std::string> string(std::string_view key, bool required = false);
  std::optional<double> number(std::string_view key, bool required = false);
  std::optional<std::int64_t> integer(std::string_view key, bool required = false);
  std::optional<bool> boolean(std::string_view key, bool required = false);
  // A sub-table, or nullptr (absent, or not a table: recorded).
  const toml::table* table(std::string_view key);
  // An array of tables ([[key]]), empty when absent.
  std::vector<const toml::table*> tables(std::string_view key);
  // A node of any type, marked as known.
  const toml::node* node(std::string_view key);

  // Reports every key of the table that nothing asked for.
  void finish() const;

  Problems& problems() const { return *problems_; }

 private:
  const toml::node* lookup(std::string_view key, bool required);

  const toml::table* table_;
  std::string path_;
  Problems* problems_;
  std::set<std::string, std::less<>> known_;
};

}  // namespace rig::procedures::internal
