// Session management: rig tag ID TAG... [--remove], rig note ID TEXT, rig sensor ID SERIAL,
// rig delete ID --yes. Each change is recorded as an event of the session, with who made it.
#include <iostream>
#include <memory>

#include "command.h"
#include "output.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/session_admin.h"

namespace rig::cli {

namespace {

struct TagArgs {
  SessionArg session;
  std::vector<std::string> tags;
  bool remove = false;
};

int run_tag(const GlobalOptions& global, const TagArgs& args) {
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  const auto tags = args.remove ? app::remove_tags(store, session, args.tags, app::current_user())
                                : app::add_tags(store, session, args.tags, app::current_user());
  if (global.json) {
    print_json({{"session", session}, {"tags", tags}});
  } else {
    std::cout << "session " << session << " tags:";
    for (const auto& t : tags) std::cout << ' ' << app::terminal_text(t);
    std::cout << (tags.empty() ? " none\n" : "\n");
  }
  return 0;
}

struct TextArgs {
  SessionArg session;
  std::string text;
};

int run_note(const GlobalOptions& global, const TextArgs& args) {
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  app::set_notes(store, session, args.text, app::current_user());
  if (global.json)
    print_json({{"session", session}, {"notes", args.text}});
  else
    std::cerr << "session " << session << ": notes saved\n";
  return 0;
}

int run_sensor(const GlobalOptions& global, const TextArgs& args) {
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  app::correct_sensor(store, session, args.text, app::current_user());
  if (global.json)
    print_json({{"session", session}, {"sensor", args.text}});
  else
    std::cerr << "session " << session << ": sensor serial is now '"
              << app::terminal_text(args.text) << "'\n";
  return 0;
}

struct DeleteArgs {
  SessionArg session;
  bool yes = false;
};

int run_delete(const GlobalOptions& global, const DeleteArgs& args) {
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const int64_t session = args.session.in(store);
  const db::SessionRecord gone = app::delete_session(store, session, args.yes);
  if (global.json)
    print_json({{"session", gone.id}, {"deleted", true}, {"steps", gone.steps}});
  else
    std::cerr << "session " << gone.id << " deleted (" << app::counted(gone.steps, "step") << ")\n";
  return 0;
}

}  // namespace

void register_tag(Commands& commands) {
  auto args = std::make_shared<TagArgs>();
  CLI::App* cmd = add_command(commands, "tag", "Tag a session (or remove tags with --remove)");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("tags", args->tags, "Tags (1 to 64 characters each)")->required();
  cmd->add_flag("--remove", args->remove, "Remove the tags instead");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_tag(commands.global, *args); };
  });
}

void register_note(Commands& commands) {
  auto args = std::make_shared<TextArgs>();
  CLI::App* cmd = add_command(commands, "note", "Set a session's notes ('' clears them)");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("text", args->text, "The notes")->required();
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_note(commands.global, *args); };
  });
}

void register_sensor(Commands& commands) {
  auto args = std::make_shared<TextArgs>();
  CLI::App* cmd = add_command(commands, "sensor", "Correct the sensor serial of a session");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_option("serial", args->text, "The right serial ('' clears it)")->required();
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_sensor(commands.global, *args); };
  });
}

void register_delete(Commands& commands) {
  auto args = std::make_shared<DeleteArgs>();
  CLI::App* cmd = add_command(commands, "delete",
                              "Delete a session and all of it, in one transaction (needs --yes)");
  cmd->add_option("id", args->session.text, kSessionHelp)->required();
  cmd->add_flag("--yes", args->yes, "Confirm the deletion");
  cmd->callback([&commands, args] {
    commands.selected = [&commands, args] { return run_delete(commands.global, *args); };
  });
}

}  // namespace rig::cli
