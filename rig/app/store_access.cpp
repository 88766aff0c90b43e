#include "rig/app/store_access.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rig::app {

namespace {

bool writable(const std::filesystem::path& path) { return ::access(path.c_str(), W_OK) == 0; }

std::filesystem::path folder_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// A WAL file with content holds commits the main file does not have yet: an immutable open
// would not see them.
bool pending_wal(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path wal = path;
  wal += "-wal";
  return std::filesystem::exists(wal, ec) && std::filesystem::file_size(wal, ec) > 0;
}

// An archive nobody may write: SQLite's read-only WAL reader needs to create the -shm file
// beside the database, which a read-only folder refuses. The file cannot change under us then,
// so it is opened as immutable.
db::Store open_read_only(const std::filesystem::path& path) {
  try {
    return db::Store(path, db::Database::Mode::kReadOnly);
  } catch (const db::Error&) {
    if ((writable(path) && writable(folder_of(path))) || pending_wal(path)) throw;
  }
  return db::Store(path, db::Database::Mode::kArchive);
}

void require_creatable(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path folder = folder_of(path);
  if (!std::filesystem::is_directory(folder, ec))
    throw std::invalid_argument("cannot create database " + path.string() + ": " +
                                folder.string() + ": " + std::strerror(ENOENT));
  if (!writable(folder))
    throw std::invalid_argument("cannot create database " + path.string() + ": " +
                                std::strerror(errno));
}

db::Store open_existing_or_new(const std::filesystem::path& path, StoreAccess access) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (access != StoreAccess::kCreate && !exists) {
    throw std::invalid_argument("no database at " + path.string() +
                                " (import or run a session first, or pass --db)");
  }
  if (!exists) require_creatable(path);
  if (access == StoreAccess::kRead) return open_read_only(path);
  if (exists && !writable(path))
    throw std::invalid_argument("cannot write database " + path.string() + ": " +
                                std::strerror(errno));
  return db::Store(path, db::Database::Mode::kReadWrite);
}

}  // namespace

db::Store open_store(const std::filesystem::path& path, StoreAccess access) {
  try {
    return open_existing_or_new(path, access);
  } catch (const db::DatabaseRefused&) {
    throw;  // already names the file and what is wrong with it; the user's to fix (exit 2)
  } catch (const db::Error& e) {
    throw std::runtime_error("cannot open database " + path.string() + ": " + e.reason());
  }
}

}  // namespace rig::app
