// A small TOML lexer: just enough to skip strings and comments, track bracket nesting, and
// count the segments of every key (in a [table] header, before '=' at the start of a line, and
// after '{' or ',' inside an inline table).
#include "rig/drivers/toml_guard.h"

#include <vector>

namespace rig::drivers {
namespace {

class ShapeScanner {
 public:
  explicit ShapeScanner(std::string_view text) : text_(text) {}

  std::optional<TomlShapeProblem> run() {
    bool line_start = true;
    while (i_ < text_.size() && !problem_) {
      const char c = text_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
        line_start = open_.empty();  // inside a multi-line array no key starts
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
        continue;
      }
      const bool key_here = line_start;
      line_start = false;
      if (key_here && c != '[' && c != '#') start_key();
      if (c == '#') {
        skip_comment();
        continue;
      }
      if (c == '"' || c == '\'') {
        skip_string(c);
        continue;
      }
      if (c == '[' || c == '{') open(c, key_here);
      if (c == ']' || c == '}') close();
      if (c == '=') in_key_ = false;
      if (c == ',' && !open_.empty() && open_.back() == '{') start_key();
      if (c == '.' && in_key_ && ++segments_ > kMaxTomlKeySegments) {
        fail("a key of more than " + std::to_string(kMaxTomlKeySegments) + " dotted parts");
      }
      ++i_;
    }
    return problem_;
  }

 private:
  void fail(const std::string& message) { problem_ = TomlShapeProblem{line_, message}; }

  void start_key() {
    in_key_ = true;
    segments_ = 1;
  }

  void open(char c, bool key_here) {
    // '[' where a key may start is a table header ([a.b] or [[a.b]]): its content is a key.
    const bool header = c == '[' && (key_here || (!open_.empty() && open_.back() == 'h'));
    open_.push_back(header ? 'h' : c);
    if (static_cast<int>(open_.size()) > kMaxTomlNesting) {
      fail("nested more than " + std::to_string(kMaxTomlNesting) + " levels deep");
    }
    if (header || c == '{') {
      start_key();
    } else {
      in_key_ = false;
    }
  }

  void close() {
    if (!open_.empty()) open_.pop_back();
    in_key_ = false;
  }

  void skip_comment() {
    while (i_ < text_.size() && text_[i_] != '\n') ++i_;
  }

  bool at_triple(char quote) const {
    return i_ + 2 < text_.size() && text_[i_] == quote && text_[i_ + 1] == quote &&
           text_[i_ + 2] == quote;
  }

  // Skips a string (a value, or a quoted key segment whose dots do not count), counting the
  // newlines inside a multi-line one.
  void skip_string(char quote) {
    const bool multi = at_triple(quote);
    i_ += multi ? 3 : 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\\' && quote == '"') {
        i_ += 2;
        continue;
      }
      if (c == '\n') {
        if (!multi) return;  // unterminated: the parser says so, at this line
        ++line_;
      }
      if (multi ? at_triple(quote) : c == quote) {
        i_ += multi ? 3 : 1;
        // Up to two quotes before the closing three are content: """a""""
        for (int extra = 0; multi && extra < 2 && i_ < text_.size() && text_[i_] == quote; ++extra)
          ++i_;
        return;
      }
      ++i_;
    }
  }

  std::string_view text_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::vector<char> open_;  // '[' array, '{' inline table, 'h' table header
  bool in_key_ = false;
  int segments_ = 0;
  std::optional<TomlShapeProblem> problem_;
};

}  // namespace

std::string read_toml_text(std::istream& in) {
  std::string text;
  char piece[1 << 16];
  while (text.size() <= kMaxTomlBytes && (in.read(piece, sizeof piece) || in.gcount() > 0))
    text.append(piece, static_cast<std::size_t>(in.gcount()));
  return text;
}

std::optional<TomlShapeProblem> check_toml_shape(std::string_view text) {
  if (text.size() > kMaxTomlBytes) {
    return TomlShapeProblem{
        0, "larger than " + std::to_string(kMaxTomlBytes / (1024 * 1024)) + " MiB: not a rig file"};
  }
  return ShapeScanner(text).run();
}

}  // namespace rig::drivers
