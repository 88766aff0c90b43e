// How a command opens the database. Only the commands that make sessions create a file; the
// others refuse a missing one (instead of leaving an empty ./rig.db behind), and the reading
// commands open it read-only so that an archive nobody may write still reads.
#pragma once

#include <filesystem>

#include "rig/db/store.h"

namespace rig::app {

enum class StoreAccess {
  kRead,    // must exist; opened read-only
  kWrite,   // must exist (fit, resume)
  kCreate,  // created when missing (import, run, demo)
};

// Throws std::invalid_argument naming the path when it does not exist (kRead, kWrite).
db::Store open_store(const std::filesystem::path& path, StoreAccess access);

}  // namespace rig::app
