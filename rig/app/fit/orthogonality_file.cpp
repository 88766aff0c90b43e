#include "rig/app/fit/orthogonality_file.h"

#include <Eigen/LU>  // determinant(): Core alone declares it without a definition
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <toml++/toml.h>

#include "rig/drivers/toml_messages.h"

#include "rig/drivers/toml_guard.h"

namespace rig::app {

namespace {

[[noreturn]] void fail(const std::string& path, const toml::source_region& where,
                       const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(where.begin.line) + ": " + what);
}

}  // namespace

solver::Mat3 read_orthogonality_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (const auto problem = drivers::check_toml_shape(text))
    throw std::invalid_argument(path + ":" + std::to_string(problem->line) + ": " +
                                problem->message);
  toml::table table;
  try {
    table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const int line = static_cast<int>(e.source().begin.line);
    const int column = static_cast<int>(e.source().begin.column);
    throw std::invalid_argument(path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                                ": " + drivers::plain_toml_error(e.description(), text, line, column));
  }
  for (const auto& [key, node] : table) {
    if (key.str() != "C") fail(path, node.source(), "unknown key '" + std::string(key.str()) + "' (expected C)");
  }
  const toml::array* rows = table["C"].as_array();
  if (!rows) throw std::invalid_argument(path + ":1: missing C = [[...], [...], [...]] (3x3)");
  if (rows->size() != 3) fail(path, rows->source(), "C must have 3 rows");
  solver::Mat3 c;
  for (int r = 0; r < 3; ++r) {
    const toml::array* row = (*rows)[static_cast<size_t>(r)].as_array();
    if (!row || row->size() != 3) fail(path, (*rows)[static_cast<size_t>(r)].source(), "each row of C must have 3 numbers");
    for (int k = 0; k < 3; ++k) {
      const auto value = (*row)[static_cast<size_t>(k)].value<double>();
      if (!value || !std::isfinite(*value)) fail(path, (*row)[static_cast<size_t>(k)].source(), "C entries must be finite numbers");
      c(r, k) = *value;
    }
  }
  if (std::abs(c.determinant()) < 1e-6) throw std::invalid_argument(path + ": C is singular");
  return c;
}

}  // namespace rig::app
