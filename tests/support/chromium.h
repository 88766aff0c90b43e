// Debian's chromium, headless, for the tests that check what a browser builds and paints: the
// HTML report (tests/browser) and the pages of rig serve (tests/web). No mock of a browser:
// a test skips, and only skips, when chromium is not installed.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "process.h"

namespace rig::testing {

// The first of `names` that is an executable file in a directory of PATH (posix_spawn, which
// run_process uses, does not search PATH).
inline std::optional<std::string> find_on_path(std::initializer_list<const char*> names) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    for (const char* name : names) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / name;
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
        return candidate.string();
    }
  return std::nullopt;
}

// RIG_CHROMIUM, else `chromium` (Debian's package) or `chromium-browser` on the PATH.
inline std::optional<std::string> find_chromium() {
  if (const char* given = std::getenv("RIG_CHROMIUM"); given && *given) return given;
  return find_on_path({"chromium", "chromium-browser"});
}

class Chromium {
 public:
  Chromium(std::string program, const std::filesystem::path& scratch)
      : program_(std::move(program)), profile_(scratch / "chromium-profile") {}

  // The command lines are the ones the README gives; a private profile directory so that
  // tests running at once do not share one, and `timeout` so that a stuck browser fails the
  // test instead of hanging it.
  std::vector<std::string> command(const std::vector<std::string>& args) const {
    std::vector<std::string> argv;
    if (timeout_) argv = {*timeout_, "90"};
    for (const std::string& a :
         {program_, std::string("--headless"), std::string("--no-sandbox"),
          std::string("--disable-gpu"), "--user-data-dir=" + profile_.string()})
      argv.push_back(a);
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  // The DOM chromium built from `url` (file://... or http://...), after `extra` arguments
  // (e.g. --virtual-time-budget=MS to let a page's timers run first).
  std::string dump_dom(const std::string& url, const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> args = extra;
    args.push_back("--dump-dom");
    args.push_back(url);
    const auto result = run_process(command(args));
    EXPECT_EQ(result.status, 0) << result.err;
    return result.out;
  }

  // PNG bytes of `url` at 1200 x `height`.
  std::string screenshot(const std::string& url, const std::filesystem::path& png,
                         int height = 3000) const {
    const auto result = run_process(
        command({"--screenshot=" + png.string(), "--window-size=1200," + std::to_string(height),
                 "--hide-scrollbars", url}));
    EXPECT_EQ(result.status, 0) << result.err;
    std::ifstream in(png, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

 private:
  std::string program_;
  std::filesystem::path profile_;
  std::optional<std::string> timeout_ = find_on_path({"timeout"});
};

}  // namespace rig::testing
