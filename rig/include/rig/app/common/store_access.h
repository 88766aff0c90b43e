// How a command opens the database. Only the commands that make sessions create a file; the
// others refuse a missing one (instead of leaving an empty ./rig.db behind), and the reading
// commands open it read-only so that an archive nobody may write still reads.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rig/db/store.h"

namespace rig::app {

enum class StoreAccess {
  kRead,    // must exist; opened read-only
  kWrite,   // must exist (fit, resume)
  kCreate,  // created when missing (import, run, demo)
};

// No database at the path tried (its absolute form, so that a relative default names the folder
// too). `also` ends the hint, for a front end that knows another way (", or pass --db FILE").
class NoDatabase : public std::invalid_argument {
 public:
  explicit NoDatabase(const std::filesystem::path& path, std::string_view also = {});
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

// A run drives the table and must never wait on the network: it writes the rig's own SQLite
// file. Throws std::invalid_argument, with the hint to push, for the central store's URL.
void require_rig_store(const std::filesystem::path& path, std::string_view command);

// Throws NoDatabase when it does not exist (kRead, kWrite).
// The central store (postgresql://) is opened for reading and fitting; kCreate refuses it.
db::Store open_store(const std::filesystem::path& path, StoreAccess access);

}  // namespace rig::app
