// Files rig ships (rig profiles, example procedures, example CSVs): found next to the binary
// when built or installed (<prefix>/share/rig/...), else in the source tree it was built from.
#pragma once

#include <filesystem>
#include <string>

namespace rig::app {

std::filesystem::path shipped_procedure(const std::string& name);  // e.g. "paper.toml"

enum class ShippedKind { kProfile, kProcedure };

// What `--rig NAME` or `rig validate NAME` means. In this order:
//   1. the path as given, when a file is there (relative to the working directory);
//   2. for a bare name (no '/'), the shipped file of that name, with or without ".toml":
//      <prefix>/share/rig/ (profiles) or <prefix>/share/rig/procedures/, <prefix> being the
//      folder above the binary's bin/;
//   3. the same name in the source tree the binary was built from (a build tree's binary).
// A path with a '/' that names no file is returned as given (its reader says it cannot open
// it). A bare name that matches nothing is a std::invalid_argument listing what is shipped.
std::filesystem::path find_named_file(ShippedKind kind, const std::string& given);

}  // namespace rig::app
