// rig help [COMMAND]: the same text as `rig [COMMAND] --help`.
#include <iostream>
#include <memory>

#include "command.h"
#include "exit_codes.h"
#include "suggest.h"

namespace rig::cli {

void register_help(Commands& commands) {
  auto topic = std::make_shared<std::string>();
  CLI::App* cmd = commands.app.add_subcommand("help", "Show the help of rig or of one command");
  cmd->add_option("command", *topic, "The command");
  cmd->callback([&commands, topic] {
    commands.selected = [&commands, topic] {
      if (topic->empty()) {
        std::cout << commands.app.help();
        return kExitOk;
      }
      const CLI::App* sub = find_subcommand(commands.app, *topic);
      if (!sub) return fail(kExitBadInput, unknown_subcommand_message(commands.app, *topic));
      std::cout << sub->help("rig");
      return kExitOk;
    };
  });
}

}  // namespace rig::cli
