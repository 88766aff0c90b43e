// Writing the user's files.
#pragma once

#include <filesystem>
#include <string_view>

namespace rig::app {

// Writes beside the target and renames, so that a reader never sees half a file. Throws
// std::runtime_error "cannot write PATH: REASON" naming the user's path and the OS's reason.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace rig::app
