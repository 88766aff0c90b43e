// The man page and the bash completion, generated from CLI11's own description of every
// subcommand and option (their names, descriptions and allowed values), so that neither can
// drift from the command line (issue 26, item 9). The build runs `rig help --man TEMPLATE` and
// `rig help --completion bash` (hidden options) and installs what they print.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace rig::cli {

// `man_template` is roff with the hand-written prose (NAME, DESCRIPTION, EXIT STATUS, FILES)
// and three lines that are replaced: "@VERSION@" anywhere, a line ".\" @GLOBAL_OPTIONS@" by the
// global options and ".\" @COMMANDS@" by a subsection per command with its usage, arguments
// and options. std::invalid_argument when a placeholder line is missing.
std::string man_page(const CLI::App& app, const std::string& man_template,
                     const std::string& version);

// A bash completion script: `complete -F _rig rig`, completing the commands, each command's
// options and the global ones anywhere, the allowed values of an option that has them
// (`export --format` offers json csv c-header ardupilot px4), and file names after the others.
std::string bash_completion(const CLI::App& app);

}  // namespace rig::cli
