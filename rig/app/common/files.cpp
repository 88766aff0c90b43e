#include "rig/app/common/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "rig/db/database.h"

namespace rig::app {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail_os(const fs::path& target, const std::string& what, int error) {
  throw std::runtime_error(what + " " + target.string() + ": " + std::strerror(error));
}

// The temporary file until it is renamed into place: closed and removed on every other way out.
class TemporaryFile {
 public:
  explicit TemporaryFile(const fs::path& target) {
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string pattern = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
    fd_ = ::mkstemp(pattern.data());
    if (fd_ < 0) fail_os(target, "cannot write", errno);
    path_ = pattern;
  }
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  int fd() const { return fd_; }
  const fs::path& path() const { return path_; }
  void close_or_throw(const fs::path& target) {
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) fail_os(target, "cannot write", errno);
  }
  void renamed() { path_.clear(); }

 private:
  int fd_ = -1;
  fs::path path_;
};

void write_all(int fd, std::string_view bytes, const fs::path& target) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_os(target, "cannot write", errno);
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

mode_t default_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// The existing target's permission bits, or none when there is no target yet.
std::optional<mode_t> check_target(const fs::path& target,
                                   const std::vector<fs::path>& protected_files) {
  std::error_code ec;
  for (const fs::path& file : protected_files) {
    if (fs::exists(file, ec) && fs::equivalent(target, file, ec)) {
      throw std::invalid_argument("refusing to write " + target.string() + ": it is " +
                                  file.string() + ", part of the database");
    }
  }
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) {
    if (errno == ENOENT) return std::nullopt;
    fail_os(target, "cannot write", errno);
  }
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)   ? "a directory"
                       : S_ISLNK(st.st_mode) ? "a symbolic link (give the file it points to)"
                                             : "not a regular file (a FIFO, socket or device)";
    throw std::invalid_argument("refusing to write " + target.string() + ": it is " + kind);
  }
  return st.st_mode & 07777;
}

}  // namespace

std::vector<fs::path> database_files(const fs::path& database) {
  if (db::is_central_location(database.native())) return {};  // no file of ours to protect
  return {database, fs::path(database.string() + "-wal"), fs::path(database.string() + "-shm"),
          fs::path(database.string() + "-journal")};
}

void write_file_atomically(const fs::path& target, std::string_view bytes,
                           const std::vector<fs::path>& protected_files) {
  if (target.empty()) throw std::invalid_argument("no output file given");
  const std::optional<mode_t> existing = check_target(target, protected_files);
  TemporaryFile temporary(target);
  write_all(temporary.fd(), bytes, target);
  if (::fchmod(temporary.fd(), existing.value_or(default_mode())) != 0)
    fail_os(target, "cannot set the permissions of", errno);
  if (::fsync(temporary.fd()) != 0) fail_os(target, "cannot write", errno);
  temporary.close_or_throw(target);
  if (::rename(temporary.path().c_str(), target.c_str()) != 0)
    fail_os(target, "cannot write", errno);
  temporary.renamed();
  // The rename is durable once the folder's entry is on disk.
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace rig::app
