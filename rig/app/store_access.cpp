#include "rig/app/store_access.h"

#include <stdexcept>

namespace rig::app {

db::Store open_store(const std::filesystem::path& path, StoreAccess access) {
  std::error_code ec;
  if (access != StoreAccess::kCreate && !std::filesystem::exists(path, ec)) {
    throw std::invalid_argument("no database at " + path.string() +
                                " (import or run a session first, or pass --db)");
  }
  return db::Store(path, access == StoreAccess::kRead ? db::Database::Mode::kReadOnly
                                                      : db::Database::Mode::kReadWrite);
}

}  // namespace rig::app
