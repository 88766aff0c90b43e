// `rig import`: a CSV of paired readings (the format of DESIGN.md, rig/db/csv_import.h) stored
// as a new session.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "rig/db/csv_import.h"

namespace rig::app {

struct ImportRequest {
  std::filesystem::path file;      // recorded in the session as given
  std::filesystem::path database;  // created when missing
  std::optional<std::string> sensor;
  std::optional<std::string> notes;
  db::CsvLimits limits;  // finite and above 0 (the front end checks what it was given)
  std::string tool_version;
};

// Streams the file into one session in one transaction (db::import_csv), which a bad file
// rolls back (throws db::InputError); a database the import created is then removed again, so
// that a bad file leaves no trace at all.
db::ImportResult import_session(const ImportRequest& request);

}  // namespace rig::app
