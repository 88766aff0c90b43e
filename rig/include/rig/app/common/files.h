// Writing a generated file (an export, a certificate) so that it is all or nothing, never
// anywhere but where the user said, and never over the database it came from.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace rig::app {

// Writes `bytes` to `target` through a temporary file made with mkstemp in the target's folder
// (O_EXCL: a planted symlink is never followed), fsynced, then renamed over the target.
// - An existing target keeps its permission bits; a new one gets 0666 less the umask.
// - Refused with std::invalid_argument (the user's to fix), before anything is written: a
//   target that is not a regular file (a directory, FIFO, device or symlink), and any of
//   `protected_files` (the database, its -wal and -shm), however the path is spelled.
// - OS failures throw std::runtime_error naming the user's path and the reason.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes,
                           const std::vector<std::filesystem::path>& protected_files = {});

// The database file and its WAL and shared-memory files: what an export must never replace.
std::vector<std::filesystem::path> database_files(const std::filesystem::path& database);

}  // namespace rig::app
