// Strict reading of a TOML table: every key must be known, every value of the right type, and
// every problem is a ProfileError naming the file and the line. Shared by the rig profile and
// the simulator's truth file.
#pragma once

#include "rig/drivers/spelling.h"

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/drivers/errors.h"
#include "rig/drivers/toml_guard.h"
#include "rig/drivers/toml_messages.h"

namespace rig::drivers::detail {

class TomlSection {
 public:
  TomlSection(const toml::table& table, std::string path, const std::string& file)
      : table_(&table), path_(std::move(path)), file_(&file) {}

  const std::string& path() const noexcept { return path_; }
  const std::string& file() const noexcept { return *file_; }
  int line() const noexcept { return static_cast<int>(table_->source().begin.line); }
  const toml::table& table() const noexcept { return *table_; }
  bool has(std::string_view key) const { return table_->contains(key); }

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw ProfileError(*file_, line, message);
  }
  [[noreturn]] void fail_key(std::string_view key, const std::string& message) const {
    const toml::node* node = table_->get(key);
    fail(node ? line_of(*node) : line(), full(key) + ": " + message);
  }
  // "path.key must be > 0 deg/s (got 0)": a sentence about the key's value.
  [[noreturn]] void fail_value(std::string_view key, const std::string& must) const {
    fail(key_line(key), full(key) + " " + must);
  }

  // Unknown keys are errors: a typo must not silently fall back to a default.
  void allow_only(std::initializer_list<std::string_view> keys) const {
    for (auto&& [key, node] : *table_) {
      bool known = false;
      for (auto k : keys) known = known || k == key.str();
      if (known) continue;
      const auto meant = closest_spelling(key.str(), keys);
      fail(line_of(node), "unknown key '" + full(key.str()) + "'" +
                              (meant ? "; did you mean '" + full(*meant) + "'?" : ""));
    }
  }

  std::optional<TomlSection> section(std::string_view key, bool required = false) const {
    const toml::node* node = table_->get(key);
    if (!node) {
      if (required) fail(line(), "missing required table '" + full(key) + "'");
      return std::nullopt;
    }
    if (!node->is_table()) fail(line_of(*node), "'" + full(key) + "' must be a table");
    return TomlSection(*node->as_table(), full(key), *file_);
  }

  std::optional<std::string> string(std::string_view key, bool required = false) const {
    const toml::node* node = lookup(key, required);
    if (!node) return std::nullopt;
    if (!node->is_string()) fail(line_of(*node), "'" + full(key) + "' must be a string");
    return node->as_string()->get();
  }
  std::optional<double> number(std::string_view key, bool required = false) const {
    const toml::node* node = lookup(key, required);
    if (!node) return std::nullopt;
    if (node->is_integer()) return static_cast<double>(node->as_integer()->get());
    if (!node->is_floating_point()) fail(line_of(*node), "'" + full(key) + "' must be a number");
    return finite(*node, key, node->as_floating_point()->get());
  }
  std::optional<long long> integer(std::string_view key, bool required = false) const {
    const toml::node* node = lookup(key, required);
    if (!node) return std::nullopt;
    if (!node->is_integer()) fail(line_of(*node), "'" + full(key) + "' must be an integer");
    return node->as_integer()->get();
  }
  std::optional<bool> boolean(std::string_view key, bool required = false) const {
    const toml::node* node = lookup(key, required);
    if (!node) return std::nullopt;
    if (!node->is_boolean()) fail(line_of(*node), "'" + full(key) + "' must be true or false");
    return node->as_boolean()->get();
  }
  // An array of exactly N numbers.
  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(std::string_view key) const {
    const toml::node* node = table_->get(key);
    if (!node) return std::nullopt;
    const toml::array* array = node->as_array();
    if (!array || array->size() != N) {
      fail(line_of(*node),
           "'" + full(key) + "' must be an array of " + std::to_string(N) + " numbers");
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      const toml::node& item = (*array)[i];
      if (item.is_integer())
        out[i] = static_cast<double>(item.as_integer()->get());
      else if (item.is_floating_point())
        out[i] = finite(item, key, item.as_floating_point()->get());
      else
        fail(line_of(item), "'" + full(key) + "' must be an array of numbers");
    }
    return out;
  }
  int key_line(std::string_view key) const {
    const toml::node* node = table_->get(key);
    return node ? line_of(*node) : line();
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (auto&& [key, node] : *table_) out.emplace_back(key.str());
    return out;
  }

  static int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

  // nan and inf are TOML floats, and would reach a device's rate register (issue 10).
  double finite(const toml::node& node, std::string_view key, double value) const {
    if (!std::isfinite(value)) fail(line_of(node), "'" + full(key) + "' must be a finite number");
    return value;
  }

 private:
  std::string full(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  const toml::node* lookup(std::string_view key, bool required) const {
    const toml::node* node = table_->get(key);
    if (!node && required) fail(line(), "missing required key '" + full(key) + "'");
    return node;
  }

  const toml::table* table_;
  std::string path_;
  const std::string* file_;
};

// Parses TOML text; a syntax error becomes ProfileError "file:line:column: plain words".
inline toml::table parse_toml(const std::string& text, const std::string& file) {
  if (const auto problem = check_toml_shape(text))
    throw ProfileError(file, problem->line, problem->message);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const int line = static_cast<int>(e.source().begin.line);
    const int column = static_cast<int>(e.source().begin.column);
    throw ProfileError(file, line, column, plain_toml_error(e.description(), text, line, column));
  }
}

}  // namespace rig::drivers::detail
