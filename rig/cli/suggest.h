// "did you mean" for the command line's words.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace rig::cli {

// The subcommand named `name`, or null.
const CLI::App* find_subcommand(const CLI::App& app, const std::string& name);

// "unknown subcommand 'sesions'; did you mean 'sessions'?" (or the list of commands).
std::string unknown_subcommand_message(const CLI::App& app, const std::string& word);

}  // namespace rig::cli
