#include "rig/app/common/store_access.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "common/process.h"

namespace rig::app {

namespace {

std::string absolute_text(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return ec ? path.string() : absolute.string();
}

}  // namespace

NoDatabase::NoDatabase(const std::filesystem::path& path, std::string_view also)
    : std::invalid_argument("no database at " + absolute_text(path) +
                            " (import or run a session first" + std::string(also) + ")"),
      path_(path) {}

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
  } catch (const db::SchemaNeedsMigration&) {
    // A store written by an older rig: a reading command migrates it when it may write it
    // (as every writing command would), rather than refuse to show what is in it.
    if (!writable(path) || !writable(folder_of(path))) throw;
    { db::Store migrated(path, db::Database::Mode::kReadWrite); }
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
    throw std::invalid_argument("cannot create database " + path.string() + ": " + folder.string() +
                                ": " + std::strerror(ENOENT));
  if (!writable(folder))
    throw std::invalid_argument("cannot create database " + path.string() + ": " +
                                std::strerror(errno));
}

db::Store open_existing_or_new(const std::filesystem::path& path, StoreAccess access) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (access != StoreAccess::kCreate && !exists) {
    throw NoDatabase(path);
  }
  if (!exists) require_creatable(path);
  if (exists) db::refuse_empty_or_truncated(path, access == StoreAccess::kCreate);
  if (access == StoreAccess::kRead) return open_read_only(path);
  if (exists && !writable(path))
    throw std::invalid_argument("cannot write database " + path.string() + ": " +
                                std::strerror(errno));
  return db::Store(path, db::Database::Mode::kReadWrite);
}

// Sessions left running by a process that is gone are marked interrupted by the next command
// that opens the database (issue 10), so that nobody reads `running` for a dead run. A reading
// command does it too when it may write the file; an archive is left as it is.
db::Store with_abandoned_runs_interrupted(const std::filesystem::path& path, StoreAccess access,
                                          db::Store store) {
  if (access != StoreAccess::kRead) {
    interrupt_abandoned_runs(store);
    return store;
  }
  bool any_gone = false;
  for (const auto& lease : store.leases()) any_gone = any_gone || lease_holder_gone(lease);
  if (!any_gone || !writable(path) || !writable(folder_of(path))) return store;
  {
    db::Store writer(path, db::Database::Mode::kReadWrite);
    interrupt_abandoned_runs(writer);
  }
  return open_read_only(path);
}

}  // namespace

// The lab's central store (issue 16): sessions are made on the rigs and pushed to it, so the
// commands that make sessions refuse it; there are no run leases there to look after.
db::Store open_central(const std::filesystem::path& url, StoreAccess access) {
  if (access == StoreAccess::kCreate)
    throw std::invalid_argument(
        "the central store " + db::redacted_location(url.native()) +
        " takes sessions pushed from the rigs: run or import on a rig (its own SQLite file, "
        "--db FILE), then copy the sessions with rig push --to URL");
  if (access != StoreAccess::kRead) return db::Store(url, db::Database::Mode::kReadWrite);
  std::optional<db::Store> opened;
  try {
    opened.emplace(url, db::Database::Mode::kReadOnly);
  } catch (const db::SchemaNeedsMigration&) {
    // A store an older rig made: a reading command migrates it (one transaction, under the
    // migration lock; a role that may not alter the tables gets the server's refusal), as it
    // does a rig's file, rather than leave the lab's web UI down until the next push.
    { db::Store migrated(url, db::Database::Mode::kReadWrite); }
    opened.emplace(url, db::Database::Mode::kReadOnly);
  }
  db::Store& store = *opened;
  // One snapshot for the whole read (a command, a page): while pushes commit, a reader sees
  // every session as of one moment, whole, never its row from before and its steps after.
  store.database().execute("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY");
  return std::move(store);
}

void require_rig_store(const std::filesystem::path& path, std::string_view command) {
  if (!db::is_central_location(path.native())) return;
  throw std::invalid_argument(std::string(command) + " writes the rig's own SQLite file, never " +
                              "the central store " + db::redacted_location(path.native()) +
                              ": give --db FILE, then copy the session with rig push --to URL");
}

db::Store open_store(const std::filesystem::path& path, StoreAccess access) {
  if (db::is_central_location(path.native())) return open_central(path, access);
  try {
    return with_abandoned_runs_interrupted(path, access, open_existing_or_new(path, access));
  } catch (const db::DatabaseRefused&) {
    throw;  // already names the file and what is wrong with it; the user's to fix (exit 2)
  } catch (const db::Error& e) {
    throw std::runtime_error("cannot open database " + path.string() + ": " + e.reason());
  }
}

}  // namespace rig::app
