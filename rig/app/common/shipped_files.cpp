#include "rig/app/common/shipped_files.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

namespace rig::app {

namespace {

// <prefix>/share/rig, <prefix> being the folder above the running binary's bin/.
std::optional<std::filesystem::path> share_folder() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  return exe.parent_path().parent_path() / "share" / "rig";
}

// Where files of `kind` are looked for, the installed folder first.
std::vector<std::filesystem::path> folders_of(ShippedKind kind) {
  std::vector<std::filesystem::path> folders;
  const bool profiles = kind == ShippedKind::kProfile;
  if (const auto share = share_folder())
    folders.push_back(profiles ? *share : *share / "procedures");
  folders.emplace_back(profiles ? RIG_SOURCE_PROFILES_DIR : RIG_SOURCE_PROCEDURES_DIR);
  return folders;
}

bool is_file(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// The names (without .toml) of the shipped files of the first folder that has any.
std::string shipped_names(const std::vector<std::filesystem::path>& folders) {
  for (const auto& folder : folders) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
      if (entry.path().extension() == ".toml" && is_file(entry.path()))
        names.push_back(entry.path().stem().string());
    if (names.empty()) continue;
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    return list + " in " + folder.string();
  }
  return "none";
}

}  // namespace

std::filesystem::path shipped_procedure(const std::string& name) {
  for (const auto& folder : folders_of(ShippedKind::kProcedure))
    if (is_file(folder / name)) return folder / name;
  throw std::runtime_error("shipped procedure " + name + " not found next to the binary nor in " +
                           RIG_SOURCE_PROCEDURES_DIR);
}

std::filesystem::path find_named_file(ShippedKind kind, const std::string& given) {
  if (given.empty() || is_file(given) || given.find('/') != std::string::npos) return given;
  const auto folders = folders_of(kind);
  for (const auto& folder : folders) {
    if (is_file(folder / given)) return folder / given;
    if (is_file(folder / (given + ".toml"))) return folder / (given + ".toml");
  }
  const char* what = kind == ShippedKind::kProfile ? "rig profile" : "procedure";
  throw std::invalid_argument(std::string(what) + " '" + given +
                              "': no such file here, and rig ships none of that name (shipped: " +
                              shipped_names(folders) + ")");
}

}  // namespace rig::app
