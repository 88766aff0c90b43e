#include "suggest.h"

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

}  // namespace rig::cli
