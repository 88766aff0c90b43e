#include "rig/app/run/import.h"

#include "rig/app/common/store_access.h"

namespace rig::app {

db::ImportResult import_session(const ImportRequest& request) {
  const db::ParsedCsv parsed = db::parse_reading_csv(request.file, request.limits);
  db::Store store = open_store(request.database, StoreAccess::kCreate);
  db::ImportOptions options;
  options.sensor = request.sensor;
  options.notes = request.notes;
  options.tool_version = request.tool_version;
  return db::import_readings(store, request.file, parsed, options);
}

}  // namespace rig::app
