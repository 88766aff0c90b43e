#include "rig/app/files.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace rig::app {

namespace {

[[noreturn]] void cannot_write(const std::filesystem::path& path, const std::string& reason) {
  throw std::runtime_error("cannot write " + path.string() + ": " + reason);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  std::filesystem::path partial = path;
  partial += ".partial";
  {
    errno = 0;
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) cannot_write(path, errno ? std::strerror(errno) : "cannot open the file");
    out << text;
    out.close();
    if (!out) {
      const std::string reason = errno ? std::strerror(errno) : "write failed";
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      cannot_write(path, reason);
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    cannot_write(path, error.message());
  }
}

}  // namespace rig::app
