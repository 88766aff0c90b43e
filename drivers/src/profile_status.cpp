// The turntable's status flags in a rig profile: each from a bit of a status word, a discrete
// input or a coil, one flag one place (profile_keys.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "profile_keys.h"
#include "rig/drivers/spelling.h"

namespace rig::drivers::detail {

namespace {

FlagSource parse_flag(const TomlSection& s, const char* key, FlagSource fallback) {
  if (!s.has(key)) return fallback;
  FlagSource f;
  f.line = s.key_line(key);
  if (s.table().get(key)->is_table()) {
    f.input = parse_register(s, key);
    require_table(s, *f.input, {Table::kDiscrete, Table::kCoil});
  } else {
    f.bit = int_in(s, key, 0, 15, true, 0);
  }
  return f;
}

template <typename Bits>
void parse_bits(const TomlSection& s,
                std::initializer_list<std::pair<const char*, FlagSource Bits::*>> f, Bits& bits) {
  std::vector<std::string_view> names;
  for (const auto& [name, member] : f) names.push_back(name);
  for (const auto& key : s.keys()) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      const auto meant = closest_spelling(key, names);
      s.fail(s.key_line(key),
             "unknown key '" + s.path() + "." + key + "'" +
                 (meant ? "; did you mean '" + s.path() + "." + *meant + "'?" : ""));
    }
  }
  std::vector<int> seen;
  for (const auto& [name, member] : f) {
    bits.*member = parse_flag(s, name, bits.*member);
    if ((bits.*member).input) continue;
    if (std::find(seen.begin(), seen.end(), (bits.*member).bit) != seen.end()) {
      s.fail_key(name, "bit " + std::to_string((bits.*member).bit) + " is used twice");
    }
    seen.push_back((bits.*member).bit);
  }
}

std::size_t status_word(std::vector<Register>& words, const Register& reg,
                        const std::string& file) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    const Register& w = words[i];
    if (w.table != reg.table || w.address != reg.address) continue;
    if (w.format.type != reg.format.type || w.format.order != reg.format.order) {
      throw ProfileError(
          file, reg.line,
          reg.name + ": the same word as " + w.name + " must have the same type and order");
    }
    return i;
  }
  words.push_back(reg);
  return words.size() - 1;
}

// "bit 3 of turntable.registers.status" / "discrete input 2": a flag's place, in messages.
std::string place_of(const Register& word, int bit) {
  if (word.table == Table::kCoil || word.table == Table::kDiscrete) return describe_output(word);
  return "bit " + std::to_string(bit) + " of " + word.name;
}

// Derives the status words (with the discrete inputs and coils flags are read from) and each
// flag's place in them, and refuses a place that would mean two things (the same flag of
// several axes in one place is "for every axis", and allowed).

}  // namespace

void parse_table_bits(const TomlSection& s, StatusBits& bits) {
  parse_bits<StatusBits>(s,
                         {{"enabled", &StatusBits::enabled},
                          {"fault", &StatusBits::fault},
                          {"estop", &StatusBits::estop}},
                         bits);
}

void parse_axis_bits(const TomlSection& s, AxisStatusBits& bits) {
  parse_bits<AxisStatusBits>(s,
                             {{"moving", &AxisStatusBits::moving},
                              {"in_position", &AxisStatusBits::in_position},
                              {"homed", &AxisStatusBits::homed},
                              {"limit", &AxisStatusBits::limit}},
                             bits);
}

void derive_status(TurntableProfile& t, const std::string& file, Problems& problems) {
  t.status_words.clear();
  if (t.status) t.status_words.push_back(*t.status);
  struct Use {
    std::size_t word;
    int bit;
    std::string flag;
    std::string owner;
    int line;
  };
  std::vector<Use> uses;
  // A flag's place: its own input, else a bit of `word` (the axis' or the table's status word).
  const auto place = [&](const FlagSource& f, const std::optional<Register>& word,
                         const std::string& owner, const char* flag,
                         int line) -> std::optional<StatusBit> {
    std::optional<StatusBit> b;
    problems.check([&] {
      const int at = f.line ? f.line : line;
      if (f.input) {
        b = StatusBit{status_word(t.status_words, *f.input, file), 0};
      } else if (word) {
        b = StatusBit{status_word(t.status_words, *word, file), f.bit};
      } else if (f.line || std::string_view(flag) != "limit") {
        throw ProfileError(file, at,
                           owner + "." + flag + ": bit " + std::to_string(f.bit) +
                               " of a status word, but the profile has none (no "
                               "turntable.registers.status): give one, or make " +
                               flag +
                               " a discrete input or coil, { table = \"discrete\", address = N }");
      }
      if (b) uses.push_back({b->word, b->bit, flag, owner, at});
    });
    return b;
  };
  const int table_line = t.status ? t.status->line : 0;
  const StatusBits& tb = t.status_bits;
  const std::string table_owner = "turntable.status_bits";
  t.table_status.enabled =
      place(tb.enabled, t.status, table_owner, "enabled", table_line).value_or(StatusBit{});
  t.table_status.fault =
      place(tb.fault, t.status, table_owner, "fault", table_line).value_or(StatusBit{});
  t.table_status.estop =
      place(tb.estop, t.status, table_owner, "estop", table_line).value_or(StatusBit{});
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisRegisters& axis = t.axes[i];
    const std::optional<Register>& word = axis.status ? axis.status : t.status;
    const AxisStatusBits& b = axis.status_bits;
    AxisStatusSource& src = t.axis_status[i];
    const std::string owner = "turntable.axes." + std::string(kAxisNames[i]);
    const int line = axis.status ? axis.status->line : axis.target.line;
    src.moving = place(b.moving, word, owner, "moving", line).value_or(StatusBit{});
    src.in_position = place(b.in_position, word, owner, "in_position", line).value_or(StatusBit{});
    src.homed = place(b.homed, word, owner, "homed", line).value_or(StatusBit{});
    src.limit = place(b.limit, word, owner, "limit", line);
  }
  for (std::size_t a = 0; a < uses.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      const Use& x = uses[a];
      const Use& y = uses[b];
      if (x.word != y.word || x.bit != y.bit || x.flag == y.flag) continue;
      problems.check([&] {
        throw ProfileError(file, x.line,
                           x.owner + ": " + x.flag + " is " +
                               place_of(t.status_words[x.word], x.bit) + ", which is already " +
                               y.owner + " " + y.flag);
      });
      break;
    }
  }
}

}  // namespace rig::drivers::detail
