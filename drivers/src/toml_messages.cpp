// toml++ 3.x words its errors "Error while parsing WHAT: DETAIL" (parser.inl). Each case below
// is one a person writing a rig file runs into; anything else keeps toml++'s detail, stripped of
// the prefix and with its escapes ('\n', EOF) said in words.
#include "rig/drivers/toml_messages.h"

#include <algorithm>
#include <array>

namespace rig::drivers {

namespace {

using namespace std::string_view_literals;

std::string_view line_of(std::string_view text, int line) {
  for (int n = 1; n < line; ++n) {
    const auto nl = text.find('\n');
    if (nl == std::string_view::npos) return {};
    text.remove_prefix(nl + 1);
  }
  return text.substr(0, text.find('\n'));
}

bool in_word(char c) { return " \t\r=,[]{}#"sv.find(c) == std::string_view::npos; }

// The bare word around `column`: the value toml++ could not read ("fast", "1.2.3", "tru").
std::string word_at(std::string_view line, int column) {
  std::size_t begin = std::min(static_cast<std::size_t>(std::max(column - 1, 0)), line.size());
  std::size_t end = begin;
  while (begin > 0 && in_word(line[begin - 1])) --begin;
  while (end < line.size() && in_word(line[end])) ++end;
  return std::string(line.substr(begin, end - begin));
}

// What toml++ "saw", in words: "the end of the line", "the end of the file", "'y'".
std::string saw_in(std::string_view detail) {
  const auto at = detail.rfind("saw "sv);
  if (at == std::string_view::npos) return {};
  std::string_view saw = detail.substr(at + 4);
  if (saw == "'\\n'"sv || saw == "'\\r'"sv) return "the end of the line";
  if (saw == "EOF"sv) return "the end of the file";
  if (saw == "comma"sv) return "','";
  return std::string(saw);
}

// The first 'quoted' name in a detail: "cannot redefine existing table 'a'" -> a.
std::string quoted_in(std::string_view detail) {
  const auto open = detail.find('\'');
  const auto close = open == std::string_view::npos ? open : detail.find('\'', open + 1);
  if (close == std::string_view::npos) return {};
  return std::string(detail.substr(open + 1, close - open - 1));
}

std::string replaced(std::string text, std::string_view from, std::string_view to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// toml++'s own words, without its escapes.
std::string cleaned(std::string_view detail) {
  std::string text(detail);
  text = replaced(std::move(text), "saw '\\n'", "found the end of the line");
  text = replaced(std::move(text), "saw EOF", "found the end of the file");
  text = replaced(std::move(text), "encountered end-of-file", "the file ends here");
  text = replaced(std::move(text), " (inclusive)", "");
  // toml++ 3.3 misstates the hour's range.
  text = replaced(std::move(text), "hour between 0 to 59", "hour between 0 and 23");
  return replaced(std::move(text), "saw ", "found ");
}

bool is_number(std::string_view what) {
  constexpr std::array kinds{"floating-point"sv, "decimal integer"sv, "hexadecimal integer"sv,
                             "octal integer"sv, "binary integer"sv, "integer"sv};
  return std::find(kinds.begin(), kinds.end(), what) != kinds.end();
}

std::string not_a_value(const std::string& word) {
  if (word.empty()) return "a value is missing";
  return "'" + word + "' is not a value: text needs quotes (\"" + word +
         "\"); numbers, true and false do not";
}

std::string redefined(std::string_view what, std::string_view detail) {
  const std::string name = quoted_in(detail);
  if (detail.starts_with("cannot redefine existing table"sv)) {
    if (what == "table header"sv) return "table [" + name + "] is defined twice";
    return "duplicate key '" + name + "': it is already a table above";
  }
  if (detail.ends_with(" as table"sv)) {
    return "'" + name + "' is already set to a value above; it cannot also be a table";
  }
  return "duplicate key '" + name + "': it is already set above";
}

// toml++ calls a multi-line string a "string" too: the opening quotes on the line tell.
std::string in_string(std::string_view what, std::string_view detail, std::string_view line) {
  const bool literal = what.find("literal"sv) != std::string_view::npos;
  const std::string_view triple = literal ? "'''"sv : R"(""")"sv;
  const bool multiline = what.find("multi-line"sv) != std::string_view::npos ||
                         line.find(triple) != std::string_view::npos;
  if (detail.starts_with("unknown escape sequence"sv)) {
    return "unknown escape " + quoted_in(detail) +
           " in a string: write \\\\ for a backslash, or put the text in single quotes";
  }
  if (detail.find("control character"sv) != std::string_view::npos ||
      detail.find("end-of-file"sv) != std::string_view::npos) {
    const std::string quote = literal ? (multiline ? "'''" : "'") : (multiline ? "\"\"\"" : "\"");
    return "the string is not closed: its closing " + quote + " is missing" +
           (multiline ? " before the end of the file" : " on this line");
  }
  return "in this string: " + cleaned(detail);
}

std::string in_array(std::string_view detail) {
  if (detail.find("end-of-file"sv) != std::string_view::npos || saw_in(detail) == "the end of the file")
    return "the array is not closed: its ']' is missing";
  if (detail.starts_with("expected comma or closing ']'"sv)) {
    return "expected ',' or ']' in the array, found " + saw_in(detail) +
           " (is its closing ']' missing?)";
  }
  if (detail.starts_with("expected value or closing ']'"sv)) {
    return "a comma with no value before it in the array";
  }
  return "in this array: " + cleaned(detail);
}

std::string in_inline_table(std::string_view detail) {
  if (detail.find("dangling comma"sv) != std::string_view::npos) {
    return "a comma before '}': an inline table takes no trailing comma";
  }
  if (detail.starts_with("expected key-value pair or closing '}'"sv)) {
    return "a comma with no key = value before it in the inline table";
  }
  const std::string saw = saw_in(detail);
  if (saw == "the end of the line" || saw == "the end of the file") {
    return "the inline table is not closed: a '}' is missing (an inline table { ... } ends on "
           "the line it starts)";
  }
  if (detail.starts_with("expected comma or closing '}'"sv)) {
    return "expected ',' or '}' in the inline table, found " + saw;
  }
  return "in this inline table: " + cleaned(detail);
}

std::string in_key_value(std::string_view detail) {
  if (detail.starts_with("expected '='"sv)) return "expected '=' after the key, found " + saw_in(detail);
  if (detail.starts_with("expected a comment or whitespace"sv)) {
    return "unexpected " + saw_in(detail) +
           " after the value: one key = value per line (a comment starts with '#')";
  }
  if (detail.starts_with("expected value"sv)) {
    const std::string saw = saw_in(detail);
    if (saw == "the end of the line" || saw == "the end of the file")
      return "a value is missing after '='";
    return "expected a value after '=', found " + saw;
  }
  return cleaned(detail);
}

}  // namespace

std::string plain_toml_error(std::string_view description, std::string_view text, int line,
                             int column) {
  std::string_view detail = description;
  std::string_view what;
  if (constexpr auto prefix = "Error while parsing "sv; detail.starts_with(prefix)) {
    detail.remove_prefix(prefix.size());
    if (const auto colon = detail.find(": "sv); colon != std::string_view::npos) {
      what = detail.substr(0, colon);
      detail.remove_prefix(colon + 2);
    }
  }
  const std::string_view source_line = line_of(text, line);
  const std::string word = word_at(source_line, column);

  if (detail.starts_with("cannot redefine existing"sv)) return redefined(what, detail);
  if (what == "table header"sv && detail.starts_with("expected ']'"sv)) {
    const auto first = source_line.find_first_not_of(" \t");
    if (first != std::string_view::npos && source_line.substr(first).starts_with("[["sv))
      return "expected ']]' to close the [[array of tables]] header";
    return "expected ']' to close the table header";
  }
  if (what == "table header"sv && detail.starts_with("expected a comment or whitespace"sv)) {
    return "unexpected " + saw_in(detail) + " after the table header: only a comment may follow "
           "its ']'";
  }
  if (detail == "could not determine value type"sv || what == "boolean"sv)
    return not_a_value(word);
  if (is_number(what)) {
    std::string message = "'" + word + "' is not a valid number";
    if (detail.find("leading zero"sv) != std::string_view::npos)
      message += " (no leading zeros: write 7, not 07)";
    else if (detail.find("underscore"sv) != std::string_view::npos)
      message += " (an underscore must stand between two digits)";
    return message;
  }
  if (what == "date"sv || what == "time"sv || what == "date-time"sv)
    return "'" + word + "' is not a valid " + std::string(what) + ": " + cleaned(detail);
  if (what.find("string"sv) != std::string_view::npos)
    return in_string(what, detail, source_line);
  if (what == "array"sv) return in_array(detail);
  if (what == "inline table"sv) return in_inline_table(detail);
  if (what == "key-value pair"sv) return in_key_value(detail);
  if (detail.starts_with("expected keys, tables, whitespace or comments"sv)) {
    return "a line must start with a key, a [table] header or a comment, not " + saw_in(detail);
  }
  if (detail.starts_with("expected bare key starting character"sv)) {
    return "expected a key (letters, digits, '_' and '-', or a \"quoted key\"), found " +
           saw_in(detail);
  }
  if (what.empty()) return cleaned(detail);
  return "in this " + std::string(what) + ": " + cleaned(detail);
}

}  // namespace rig::drivers
