#include "rig/app/common/shipped_files.h"

#include <stdexcept>

namespace rig::app {

std::filesystem::path shipped_procedure(const std::string& name) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rig" / "procedures" / name;
    if (std::filesystem::exists(installed, ec)) return installed;
  }
  const auto source = std::filesystem::path(RIG_SOURCE_PROCEDURES_DIR) / name;
  if (std::filesystem::exists(source, ec)) return source;
  throw std::runtime_error("shipped procedure " + name + " not found next to the binary nor in " +
                           RIG_SOURCE_PROCEDURES_DIR);
}

}  // namespace rig::app
