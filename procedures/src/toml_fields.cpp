#include "toml_fields.h"

#include "rig/drivers/spelling.h"

#include <cmath>

namespace rig::procedures::internal {

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

int Fields::key_line(std::string_view key) const {
  const toml::node* node = table_->get(key);
  return node ? line_of(*node) : line();
}

std::string Fields::full(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Fields::error(std::string_view key, const std::string& message) const {
  problems_->add(key_line(key), "'" + full(key) + "' " + message);
}

const toml::node* Fields::lookup(std::string_view key, bool required) {
  known_.emplace(key);
  const toml::node* node = table_->get(key);
  if (!node && required) problems_->add(line(), "missing required key '" + full(key) + "'");
  return node;
}

std::optional<std::string> Fields::string(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (!node) return std::nullopt;
  if (!node->is_string()) {
    error(key, "must be a string");
    return std::nullopt;
  }
  return node->as_string()->get();
}

std::optional<double> Fields::number(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (!node) return std::nullopt;
  double value = 0;
  if (node->is_integer())
    value = static_cast<double>(node->as_integer()->get());
  else if (node->is_floating_point())
    value = node->as_floating_point()->get();
  else {
    error(key, "must be a number");
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error(key, "must be a finite number");
    return std::nullopt;
  }
  return value;
}

std::optional<std::int64_t> Fields::integer(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (!node) return std::nullopt;
  if (!node->is_integer()) {
    error(key, "must be an integer");
    return std::nullopt;
  }
  return node->as_integer()->get();
}

std::optional<bool> Fields::boolean(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (!node) return std::nullopt;
  if (!node->is_boolean()) {
    error(key, "must be true or false");
    return std::nullopt;
  }
  return node->as_boolean()->get();
}

const toml::table* Fields::table(std::string_view key) {
  const toml::node* node = lookup(key, false);
  if (!node) return nullptr;
  if (!node->is_table()) {
    error(key, "must be a table");
    return nullptr;
  }
  return node->as_table();
}

std::vector<const toml::table*> Fields::tables(std::string_view key) {
  std::vector<const toml::table*> out;
  const toml::node* node = lookup(key, false);
  if (!node) return out;
  const toml::array* array = node->as_array();
  if (!array) {
    error(key, "must be an array of tables ([[" + full(key) + "]])");
    return out;
  }
  for (const toml::node& item : *array) {
    if (item.is_table())
      out.push_back(item.as_table());
    else
      problems_->add(line_of(item), "'" + full(key) + "' entries must be tables");
  }
  return out;
}

const toml::node* Fields::node(std::string_view key) { return lookup(key, false); }

void Fields::finish() const {
  for (auto&& [key, node] : *table_) {
    if (known_.contains(key.str())) continue;
    const auto meant = drivers::closest_spelling(key.str(), known_);
    problems_->add(line_of(node), "unknown key '" + full(key.str()) + "'" +
                                      (meant ? "; did you mean '" + full(*meant) + "'?" : ""));
  }
}

}  // namespace rig::procedures::internal
