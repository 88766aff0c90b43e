// Files rig ships (example procedures): found next to the binary when built or installed
// (<prefix>/share/rig/...), else in the source tree the binary was built from.
#pragma once

#include <filesystem>
#include <string>

namespace rig::app {

std::filesystem::path shipped_procedure(const std::string& name);  // e.g. "paper.toml"

}  // namespace rig::app
