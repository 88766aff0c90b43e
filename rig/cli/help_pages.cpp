#include "help_pages.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rig::cli {

namespace {

constexpr const char* kGlobalGroup = "Global options";

// Roff text: backslashes and hyphens escaped, and a line that would start with a control
// character ('.' or '\'') guarded.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
    line_start = c == '\n';
  }
  return out;
}

std::vector<const CLI::App*> commands_of(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

// The options a person passes by name (not positionals, not hidden ones).
std::vector<const CLI::Option*> named_options(const CLI::App& app, bool global) {
  return app.get_options([global](const CLI::Option* o) {
    return !o->get_positional() && !o->get_group().empty() &&
           (o->get_group() == kGlobalGroup) == global;
  });
}

std::vector<const CLI::Option*> positionals(const CLI::App& app) {
  return app.get_options([](const CLI::Option* o) { return o->get_positional(); });
}

// Every spelling of an option: "-o", "--output".
std::vector<std::string> spellings(const CLI::Option& o) {
  std::vector<std::string> out;
  for (const auto& s : o.get_snames()) out.push_back("-" + s);
  for (const auto& l : o.get_lnames()) out.push_back("--" + l);
  return out;
}

bool takes_value(const CLI::Option& o) { return o.get_items_expected_max() > 0; }

bool is_help(const CLI::Option& o) {
  const auto& l = o.get_lnames();
  return std::find(l.begin(), l.end(), "help") != l.end();
}

// The allowed values CLI::IsMember adds to the type name: "TEXT:{json,csv}" -> json, csv.
std::vector<std::string> allowed_values(const CLI::Option& o) {
  const std::string type = o.get_type_name();
  const auto open = type.find('{');
  const auto close = type.find('}', open);
  std::vector<std::string> out;
  if (open == std::string::npos || close == std::string::npos) return out;
  std::stringstream list(type.substr(open + 1, close - open - 1));
  for (std::string value; std::getline(list, value, ',');) out.push_back(value);
  return out;
}

std::string joined(const std::vector<std::string>& words, const std::string& between) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : between) + w;
  return out;
}

void man_option(std::ostream& out, const CLI::Option& o) {
  std::vector<std::string> names;
  for (const auto& s : spellings(o)) names.push_back("\\fB" + roff(s) + "\\fR");
  out << ".TP\n" << joined(names, ", ");
  const std::vector<std::string> values = allowed_values(o);
  if (!values.empty()) {
    out << " \\fI" << roff(joined(values, "|")) << "\\fR";
  } else if (takes_value(o)) {
    out << " \\fI" << roff(o.get_type_name()) << "\\fR";
  }
  out << '\n' << roff(o.get_description()) << (o.get_required() ? " (required)" : "") << '\n';
}

void man_command(std::ostream& out, const CLI::App& cmd) {
  out << ".SS \"rig " << roff(cmd.get_name()) << "\"\n" << roff(cmd.get_description()) << '\n';
  out << ".PP\n\\fBrig " << roff(cmd.get_name()) << "\\fR";
  for (const CLI::Option* p : positionals(cmd)) {
    const std::string name = roff(p->get_name(true));
    out << (p->get_required() ? " \\fI" + name + "\\fR" : " [\\fI" + name + "\\fR]");
    if (p->get_items_expected_max() > 1) out << "...";
  }
  if (!named_options(cmd, false).empty()) out << " [\\fIOPTIONS\\fR]";
  out << '\n';
  for (const CLI::Option* p : positionals(cmd)) {
    out << ".TP\n\\fI" << roff(p->get_name(true)) << "\\fR\n" << roff(p->get_description())
        << '\n';
  }
  for (const CLI::Option* o : named_options(cmd, false))
    if (!is_help(*o)) man_option(out, *o);
}

void replace_line(std::string& text, const std::string& placeholder, const std::string& with) {
  const std::string line = ".\\\" " + placeholder + "\n";
  const auto at = text.find(line);
  if (at == std::string::npos)
    throw std::invalid_argument("the man page template has no line '" + line.substr(0, line.size() - 1) + "'");
  text.replace(at, line.size(), with);
}

// A word as bash reads it unquoted: CLI11 names and values are such words; a new one that is
// not (a space, a quote, a '$') must not break the script silently.
const std::string& bash_word(const std::string& word) {
  for (char c : word)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string("-_.+:,=/").find(c) == std::string::npos)
      throw std::logic_error("cannot complete '" + word + "': not a plain word");
  return word;
}

}  // namespace

std::string man_page(const CLI::App& app, const std::string& man_template,
                     const std::string& version) {
  std::string text = man_template;
  for (auto at = text.find("@VERSION@"); at != std::string::npos; at = text.find("@VERSION@"))
    text.replace(at, 9, version);
  std::ostringstream global;
  for (const CLI::Option* o : named_options(app, true)) man_option(global, *o);
  std::ostringstream commands;
  for (const CLI::App* cmd : commands_of(app)) man_command(commands, *cmd);
  replace_line(text, "@GLOBAL_OPTIONS@", global.str());
  replace_line(text, "@COMMANDS@", commands.str());
  return text;
}

std::string bash_completion(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* cmd : commands_of(app)) names.push_back(bash_word(cmd->get_name()));
  std::vector<std::string> global{"-h", "--help"};
  std::vector<std::string> global_values;  // the global options that take a value
  for (const CLI::Option* o : named_options(app, true)) {
    for (const auto& s : spellings(*o)) {
      global.push_back(bash_word(s));
      if (takes_value(*o)) global_values.push_back(s);
    }
  }
  std::ostringstream out;
  out << "# bash completion for rig, generated by `rig help --completion bash` from rig's own\n"
         "# command definitions (rig/cli/help_pages.cpp): do not edit.\n"
         "_rig() {\n"
         "  local cur prev words cword\n"
         "  _init_completion 2>/dev/null || {\n"
         "    cur=${COMP_WORDS[COMP_CWORD]}\n"
         "    prev=${COMP_WORDS[COMP_CWORD-1]}\n"
         "    words=(\"${COMP_WORDS[@]}\")\n"
         "    cword=$COMP_CWORD\n"
         "  }\n"
         "  local commands=\"" << joined(names, " ") << "\"\n"
      << "  local global=\"" << joined(global, " ") << "\"\n"
      << "  local command=\"\" i\n"
         "  for ((i = 1; i < cword; i++)); do\n"
         "    case \"${words[i]}\" in\n"
         "      " << joined(global_values, "|") << ") ((i++)) ;;\n"
      << "      -*) ;;\n"
         "      *) command=${words[i]}; break ;;\n"
         "    esac\n"
         "  done\n";
  // The value after an option: its allowed values, else a file name; nothing after a flag.
  out << "  case \"$command $prev\" in\n";
  for (const CLI::App* cmd : commands_of(app)) {
    for (const CLI::Option* o : named_options(*cmd, false)) {
      if (!takes_value(*o)) continue;
      const std::vector<std::string> values = allowed_values(*o);
      std::vector<std::string> patterns;
      for (const auto& s : spellings(*o)) patterns.push_back("\"" + cmd->get_name() + " " + bash_word(s) + "\"");
      if (values.empty()) {
        out << "    " << joined(patterns, "|") << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
      } else {
        for (const auto& v : values) bash_word(v);
        out << "    " << joined(patterns, "|") << ") COMPREPLY=($(compgen -W \"" << joined(values, " ")
            << "\" -- \"$cur\")); return ;;\n";
      }
    }
  }
  out << "  esac\n"
         "  case \"$prev\" in\n"
         "    " << joined(global_values, "|") << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n"
      << "  esac\n"
         "  if [[ -z \"$command\" ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$commands $global --version\" -- \"$cur\"))\n"
         "    return\n"
         "  fi\n"
         "  local options=\"\"\n"
         "  case \"$command\" in\n"
         "    help) COMPREPLY=($(compgen -W \"$commands\" -- \"$cur\")); return ;;\n";
  for (const CLI::App* cmd : commands_of(app)) {
    if (cmd->get_name() == "help") continue;
    std::vector<std::string> options;
    for (const CLI::Option* o : named_options(*cmd, false))
      if (!is_help(*o))
        for (const auto& s : spellings(*o)) options.push_back(bash_word(s));
    out << "    " << cmd->get_name() << ") options=\"" << joined(options, " ") << "\" ;;\n";
  }
  out << "  esac\n"
         "  if [[ \"$cur\" == -* ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$options $global\" -- \"$cur\"))\n"
         "  else\n"
         "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
         "  fi\n"
         "}\n"
         "complete -F _rig rig\n";
  return out.str();
}

}  // namespace rig::cli
