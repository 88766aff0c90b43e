#include "output.h"

#include <charconv>
#include <cstdio>
#include <iostream>

namespace rig::cli {

db::Store open_store(const GlobalOptions& global, app::StoreAccess access) {
  try {
    return app::open_store(global.db_path, access);
  } catch (const app::NoDatabase& e) {
    if (global.db_explicit) throw;  // the path it names is the one given
    throw app::NoDatabase(e.path(), ", or pass --db FILE");
  }
}

void print_json(const nlohmann::json& json) { std::cout << json.dump(2) << '\n'; }

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string fixed_trimmed(double value) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;  // shortest exact
  return std::string(buffer, end);
}

}  // namespace rig::cli
