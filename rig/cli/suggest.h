// "did you mean" for the command line's words.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace rig::cli {

// The subcommand named `name`, or null.
const CLI::App* find_subcommand(const CLI::App& app, const std::string& name);

// "unknown subcommand 'sesions'; did you mean 'sessions'?" (or the list of commands).
std::string unknown_subcommand_message(const CLI::App& app, const std::string& word);

// For CLI11's "argument was not expected": each option among `args` that `command` (the
// subcommand's name, or empty for the top level) does not know, with the closest one it does:
// "unknown option '--modle'; did you mean '--model'?", one per line. Empty when none is close.
std::string unknown_option_hints(const CLI::App& app, const std::string& command,
                                 const std::vector<std::string>& args);

}  // namespace rig::cli
