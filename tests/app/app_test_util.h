// What the rig::app tests share: a store in a temporary folder, the paper's Table 1 imported.
#pragma once

#include <filesystem>
#include <string>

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

}  // namespace rig::app::testing
