// The typed keys of a rig profile with their range checks, and a register entry (profile_keys.h).
#include "profile_keys.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rig/drivers/spelling.h"

namespace rig::drivers::detail {

// "2.5", "0", "1e+308": a value as the person wrote it, for "(got ...)".
std::string shown(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

int int_in(const TomlSection& s, std::string_view key, long long lo, long long hi, bool required,
           int fallback) {
  const auto v = s.integer(key, required);
  if (!v) return fallback;
  if (*v < lo || *v > hi) {
    s.fail_key(key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                        " (got " + std::to_string(*v) + ")");
  }
  return static_cast<int>(*v);
}

// A time in whole milliseconds, at least `lo` (0 for a latency, 1 for a timeout) and at most
// `hi`: "turntable.stop_timeout_ms must be > 0 ms and at most 600000 ms (got 0)".
std::chrono::milliseconds ms_in(const TomlSection& s, std::string_view key, long long lo,
                                long long hi, std::chrono::milliseconds fallback, bool required) {
  const auto v = s.integer(key, required);
  if (!v) return fallback;
  if (*v < lo || *v > hi) {
    const std::string low = lo == 0   ? ">= 0 ms"
                            : lo == 1 ? "> 0 ms"
                                      : ">= " + std::to_string(lo) + " ms";
    s.fail_value(key, "must be " + low + " and at most " + std::to_string(hi) + " ms (got " +
                          std::to_string(*v) + ")");
  }
  return std::chrono::milliseconds(*v);
}

// A physical quantity in (0, hi] of `unit`: "turntable.axes.phi.max_rate must be > 0 deg/s
// (got 0)". Bounded above so that a slip of the exponent (1e308) never reaches a device or the
// planner's arithmetic.
double positive_up_to(const TomlSection& s, std::string_view key, double hi, const char* unit) {
  const double v = *s.number(key, true);
  if (!(v > 0)) s.fail_value(key, "must be > 0 " + std::string(unit) + " (got " + shown(v) + ")");
  if (v > hi) {
    s.fail_value(key, "must be at most " + shown(hi) + " " + unit + " (got " + shown(v) + ")");
  }
  return v;
}

// `own_keys`: the caller checks the entry's keys itself (a command has two more).
Register parse_register(const TomlSection& parent, std::string_view key, bool own_keys) {
  const auto s = parent.section(key, true);
  if (!own_keys) s->allow_only({"table", "address", "type", "order", "scale", "offset"});
  Register r;
  r.name = s->path();
  r.line = s->line();
  const std::string table = *s->string("table", true);
  if (table == "holding")
    r.table = Table::kHolding;
  else if (table == "input")
    r.table = Table::kInput;
  else if (table == "coil")
    r.table = Table::kCoil;
  else if (table == "discrete")
    r.table = Table::kDiscrete;
  else
    s->fail_key("table", "must be holding, input, coil or discrete, not '" + table + "'");
  r.address = int_in(*s, "address", 0, 65535, true, 0);
  if (const auto type = s->string("type")) {
    const auto parsed = parse_value_type(*type);
    if (!parsed) {
      s->fail_key("type",
                  "must be int16, uint16, int32, uint32, float32 or float64, not '" + *type + "'");
    }
    r.format.type = *parsed;
  } else if (r.table == Table::kHolding || r.table == Table::kInput) {
    s->fail(s->line(), "missing required key '" + s->path() + ".type'");
  }
  if (const auto order = s->string("order")) {
    const auto parsed = parse_word_order(*order);
    if (!parsed) s->fail_key("order", "must be abcd, badc, cdab or dcba, not '" + *order + "'");
    r.format.order = *parsed;
  }
  r.format.scale = s->number("scale").value_or(1.0);
  // A scale beyond these is a mistake, and near zero it cannot be inverted to encode a target
  // (found by fuzz_codec: a subnormal scale).
  if (!(std::abs(r.format.scale) >= kMinScale && std::abs(r.format.scale) <= kMaxScale))
    s->fail_key("scale", "must be non-zero and within 1e-9 .. 1e9 in magnitude");
  r.format.offset = s->number("offset").value_or(0.0);
  if (r.address + r.count() > 65536) s->fail(s->line(), s->path() + ": runs past address 65535");
  return r;
}

void require_table(const TomlSection& s, const Register& r, std::initializer_list<Table> tables) {
  for (Table t : tables) {
    if (r.table == t) return;
  }
  std::string names;
  for (Table t : tables) names += (names.empty() ? "" : " or ") + std::string(to_string(t));
  s.fail(r.line, r.name + ": must be in the " + names + " table");
}

}  // namespace rig::drivers::detail
