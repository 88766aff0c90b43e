#include "suggest.h"

#include <algorithm>
#include <vector>

#include "rig/drivers/spelling.h"

namespace rig::cli {

const CLI::App* find_subcommand(const CLI::App& app, const std::string& name) {
  const auto found =
      app.get_subcommands([&name](const CLI::App* sub) { return sub->get_name() == name; });
  return found.empty() ? nullptr : found.front();
}

std::string unknown_subcommand_message(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  const std::string message = "unknown subcommand '" + word + "'";
  const std::string suggestion = drivers::did_you_mean(word, names);
  if (!suggestion.empty()) return message + suggestion;
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  return message + " (commands: " + list + ")";
}

std::string unknown_option_hints(const CLI::App& app, const std::string& command,
                                 const std::vector<std::string>& args) {
  const CLI::App* where = command.empty() ? &app : find_subcommand(app, command);
  if (!where) return {};
  std::vector<std::string> names;
  for (const CLI::Option* option : where->get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  std::string hints;
  for (const std::string& arg : args) {
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string word = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), word) != names.end()) continue;
    const std::string suggestion = drivers::did_you_mean(word, names);
    if (!suggestion.empty()) hints += "unknown option '" + word + "'" + suggestion + "\n";
  }
  return hints;
}

}  // namespace rig::cli
