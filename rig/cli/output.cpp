#include "output.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace rig::cli {

db::Store open_store(const GlobalOptions& global, bool write) {
  if (!write && !std::filesystem::exists(global.db_path)) {
    throw std::invalid_argument("no database at " + global.db_path +
                                " (import or run a session first, or pass --db)");
  }
  return db::Store(global.db_path, write ? db::Database::Mode::kReadWrite
                                         : db::Database::Mode::kReadOnly);
}

void print_json(const nlohmann::json& json) { std::cout << json.dump(2) << '\n'; }

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace rig::cli
