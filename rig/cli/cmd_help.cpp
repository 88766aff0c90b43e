// rig help [COMMAND]: the same text as `rig [COMMAND] --help`. Hidden, for the build: the man
// page (--man TEMPLATE) and the bash completion (--completion bash) from the same definitions.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "exit_codes.h"
#include "help_pages.h"
#include "suggest.h"
#include "version.h"

namespace rig::cli {

namespace {

// What the build asks (hidden options): the man page and the completion from these very
// command definitions (help_pages.h).
struct Generated {
  std::string man_template;  // --man TEMPLATE
  std::string completion;    // --completion bash
};

int print_generated(const CLI::App& app, const Generated& g) {
  if (!g.completion.empty()) {
    std::cout << bash_completion(app);
    return kExitOk;
  }
  std::ifstream in(g.man_template, std::ios::binary);
  if (!in) return fail(kExitBadInput, g.man_template + ": cannot read the man page template");
  std::ostringstream text;
  text << in.rdbuf();
  std::cout << man_page(app, text.str(), kVersion);
  return kExitOk;
}

}  // namespace

void register_help(Commands& commands) {
  auto topic = std::make_shared<std::string>();
  auto generated = std::make_shared<Generated>();
  CLI::App* cmd = commands.app.add_subcommand("help", "Show the help of rig or of one command");
  cmd->add_option("command", *topic, "The command");
  cmd->add_option("--man", generated->man_template, "The man page from its template")->group("");
  cmd->add_option("--completion", generated->completion, "A completion script for the shell")
      ->check(CLI::IsMember({"bash"}))
      ->group("");
  cmd->callback([&commands, topic, generated] {
    commands.selected = [&commands, topic, generated] {
      if (!generated->man_template.empty() || !generated->completion.empty())
        return print_generated(commands.app, *generated);
      if (topic->empty()) {
        // Not app.help(): that gives the help of the subcommand parsed, `help` itself.
        std::cout << commands.app.get_formatter()->make_help(&commands.app, "rig",
                                                             CLI::AppFormatMode::Normal);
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
