// How a command opens the database. Only the commands that make sessions create a file; the
// others refuse a missing one (instead of leaving an empty ./rig.db behind), and the reading
// commands open it read-only so that an archive nobody may write still reads.
#pragma once

#include <filesystem>
#include <string_view>

#include "rig/db/store.h"

namespace rig::app {

enum class StoreAccess {
  kRead,    // must exist; opened read-only
  kWrite,   // must exist (fit, resume)
  kCreate,  // created when missing (import, run, demo)
};

// A run drives the table and must never wait on the network: it writes the rig's own SQLite
// file. Throws std::invalid_argument, with the hint to push, for the central store's URL.
void require_rig_store(const std::filesystem::path& path, std::string_view command);

// Throws std::invalid_argument naming the path when it does not exist (kRead, kWrite).
// The central store (postgresql://) is opened for reading and fitting; kCreate refuses it.
db::Store open_store(const std::filesystem::path& path, StoreAccess access);

}  // namespace rig::app
