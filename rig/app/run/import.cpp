#include "rig/app/run/import.h"

#include <system_error>

#include "rig/app/common/files.h"
#include "rig/app/common/store_access.h"

namespace rig::app {

db::ImportResult import_session(const ImportRequest& request) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(request.database, ec);
  db::ImportOptions options;
  options.sensor = request.sensor;
  options.notes = request.notes;
  options.tool_version = request.tool_version;
  options.limits = request.limits;
  std::optional<db::Store> store(open_store(request.database, StoreAccess::kCreate));
  try {
    return db::import_csv(*store, request.file, options);  // streamed, in one transaction
  } catch (const db::InputError&) {
    // The transaction rolled back; a database this import made is removed too, so that a bad
    // file leaves no trace at all.
    store.reset();
    if (!existed)
      for (const auto& file : database_files(request.database)) std::filesystem::remove(file, ec);
    throw;
  }
}

}  // namespace rig::app
