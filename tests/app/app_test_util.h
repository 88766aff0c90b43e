// What the rig::app tests share: a store in a temporary folder, the paper's Table 1 imported.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "generated_readings.h"
#include "process.h"
#include "rig/app/common/store_access.h"
#include "rig/db/csv_import.h"

namespace rig::app::testing {

inline const std::string kData = RIG_TEST_DATA_DIR;

// Imports the paper's 8 attitudes (16 steps: without and with the carrier); returns the id.
inline int64_t import_paper(db::Store& store) {
  const std::string file = kData + "/paper-table1.csv";
  return db::import_readings(store, file, db::parse_reading_csv(file), {}).session_id;
}

using rig::testing::import_generated;

// The databases rig wrote at schemas v4, v5 and v8 (tests/data).
inline const std::vector<std::string> kSchemaFixtures = {"schema-v4/v4.db", "schema-v5/v5.db",
                                                         "schema-v8/v8.db"};
// A copy of one of them in `dir`, opened for writing: migrated to today's schema.
inline db::Store copied_fixture(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path copy = dir / std::filesystem::path(name).filename();
  std::filesystem::copy_file(kData + "/" + name, copy);
  return open_store(copy, StoreAccess::kWrite);
}

inline int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The text between <section id="id" and its </section>.
inline std::string section(const std::string& html, std::string_view id) {
  const auto at = html.find("<section id=\"" + std::string(id) + "\"");
  if (at == std::string::npos) return {};
  return html.substr(at, html.find("</section>", at) - at);
}

}  // namespace rig::app::testing
