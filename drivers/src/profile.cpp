#include "rig/drivers/profile.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "rig/drivers/serial_line_magnetometer.h"
#include "rig/drivers/spelling.h"
#include "rig/drivers/toml_guard.h"
#include "toml_reader.h"

namespace rig::drivers {

using detail::TomlSection;

std::string_view to_string(Table table) noexcept {
  switch (table) {
    case Table::kHolding:
      return "holding";
    case Table::kInput:
      return "input";
    case Table::kCoil:
      return "coil";
    case Table::kDiscrete:
      return "discrete";
  }
  return "?";
}

int Register::count() const noexcept {
  if (table == Table::kCoil || table == Table::kDiscrete) return 1;
  return static_cast<int>(register_count(format.type));
}

std::vector<const Register*> RigProfile::all_registers() const {
  std::vector<const Register*> out;
  if (turntable.command) out.push_back(&*turntable.command);
  for (const auto& c : turntable.commands) {
    // `disable` of a level enable is the enable output itself.
    if (c.kind == CommandWrite::Kind::kPulse || (c.kind == CommandWrite::Kind::kLevel && c.on)) {
      out.push_back(&c.output);
    }
  }
  // Status words, inputs and coils once each, however many flags share them.
  for (const auto& word : turntable.status_words) out.push_back(&word);
  if (turntable.status_words.empty() && turntable.status) out.push_back(&*turntable.status);
  if (turntable.fault_code) out.push_back(&*turntable.fault_code);
  if (turntable.watchdog) out.push_back(&turntable.watchdog->counter);
  for (const auto& axis : turntable.axes) {
    out.insert(out.end(), {&axis.target, &axis.position});
    if (axis.rate) out.push_back(&*axis.rate);
  }
  if (const auto* m = std::get_if<ModbusMagnetometerProfile>(&magnetometer.kind)) {
    for (const auto& r : m->field) out.push_back(&r);
    if (m->temperature) out.push_back(&*m->temperature);
    if (m->sample_counter) out.push_back(&*m->sample_counter);
  }
  return out;
}

std::string describe_output(const Register& reg) {
  switch (reg.table) {
    case Table::kCoil:
      return "coil " + std::to_string(reg.address);
    case Table::kDiscrete:
      return "discrete input " + std::to_string(reg.address);
    case Table::kInput:
      return "input register " + std::to_string(reg.address);
    case Table::kHolding:
      return "holding register " + std::to_string(reg.address);
  }
  return "?";
}

std::string describe_bit(const Register& word, int bit) {
  if (word.table == Table::kCoil || word.table == Table::kDiscrete) return describe_output(word);
  return "bit " + std::to_string(bit) + " of " + describe_output(word);
}

std::vector<FlagLocation> status_sources(const TurntableProfile& t) {
  std::vector<FlagLocation> out;
  const auto add = [&](std::string flag, const StatusBit& b) {
    out.push_back({std::move(flag), describe_bit(t.status_words.at(b.word), b.bit)});
  };
  add("enabled", t.table_status.enabled);
  add("fault", t.table_status.fault);
  add("estop", t.table_status.estop);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string axis = std::string(kAxisNames[i]) + " ";
    const AxisStatusSource& a = t.axis_status[i];
    add(axis + "moving", a.moving);
    add(axis + "in_position", a.in_position);
    add(axis + "homed", a.homed);
    if (a.limit) add(axis + "limit", *a.limit);
  }
  return out;
}

namespace {

// Every problem of a file at once: each part is parsed on its own, and a part that fails adds
// its error here instead of ending the parse.
class Problems {
 public:
  template <typename Part>
  void check(Part&& part) {
    try {
      part();
    } catch (const ProfileError& e) {
      for (const auto& p : e.problems()) list_.push_back(p);
    }
  }
  bool empty() const { return list_.empty(); }
  void throw_if_any() {
    if (list_.empty()) return;
    std::stable_sort(list_.begin(), list_.end(), [](const ProfileError& a, const ProfileError& b) {
      return a.line() < b.line();
    });
    throw ProfileError(std::move(list_));
  }

 private:
  std::vector<ProfileError> list_;
};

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
                                long long hi, std::chrono::milliseconds fallback,
                                bool required = false) {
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

constexpr double kMinScale = 1e-9;
constexpr double kMaxScale = 1e9;

// Physical bounds: no turntable this software drives comes near them, so a value beyond is a
// typo (a missing decimal point, a value in the wrong unit), refused before it reaches a device.
constexpr double kMaxRateDegS = 3600.0;  // ten turns a second
constexpr double kMaxAccelerationDegS2 = 1e5;
constexpr double kMaxInPositionDeg = 10.0;    // a window wider than this is not "in position"
constexpr long long kMaxTimeoutMs = 600'000;  // ten minutes
constexpr long long kMaxLatencyMs = 60'000;
// The heartbeat writes every period / 4: below 20 ms that is faster than a Modbus exchange.
constexpr long long kMinWatchdogMs = 20;
constexpr long long kMaxWatchdogMs = 60'000;

// `own_keys`: the caller checks the entry's keys itself (a command has two more).
Register parse_register(const TomlSection& parent, std::string_view key, bool own_keys = false) {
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

RtuLine parse_line(const TomlSection& s, const char* default_device) {
  RtuLine line;
  line.device = s.string("device").value_or(default_device);
  if (line.device.empty()) s.fail(s.line(), "missing required key '" + s.path() + ".device'");
  line.baud = int_in(s, "baud", 50, 4'000'000, false, line.baud);
  if (const auto parity = s.string("parity")) {
    if (*parity != "N" && *parity != "E" && *parity != "O") {
      s.fail_key("parity", "must be \"N\", \"E\" or \"O\"");
    }
    line.parity = (*parity)[0];
  }
  line.data_bits = int_in(s, "data_bits", 5, 8, false, line.data_bits);
  line.stop_bits = int_in(s, "stop_bits", 1, 2, false, line.stop_bits);
  return line;
}

Connection parse_connection(const TomlSection& s) {
  s.allow_only({"transport", "host", "port", "device", "baud", "parity", "data_bits", "stop_bits",
                "unit_id", "response_timeout_ms", "retries", "retry_backoff_ms"});
  Connection c;
  const std::string transport = *s.string("transport", true);
  if (transport == "tcp") {
    for (auto key : {"device", "baud", "parity", "data_bits", "stop_bits"}) {
      if (s.has(key)) s.fail_key(key, "is for transport = \"rtu\", not \"tcp\"");
    }
    TcpEndpoint tcp;
    tcp.host = s.string("host").value_or(tcp.host);
    tcp.port = int_in(s, "port", 0, 65535, false, tcp.port);
    c.transport = tcp;
  } else if (transport == "rtu") {
    for (auto key : {"host", "port"}) {
      if (s.has(key)) s.fail_key(key, "is for transport = \"tcp\", not \"rtu\"");
    }
    c.transport = parse_line(s, "");
  } else {
    s.fail_key("transport", "must be \"tcp\" or \"rtu\", not '" + transport + "'");
  }
  c.unit_id = int_in(s, "unit_id", 0, 247, false, c.unit_id);
  c.response_timeout = ms_in(s, "response_timeout_ms", 1, kMaxTimeoutMs, c.response_timeout);
  c.retries = int_in(s, "retries", 0, 100, false, c.retries);
  c.retry_backoff = ms_in(s, "retry_backoff_ms", 0, 60'000, c.retry_backoff);
  return c;
}

// A flag's value: a bit of the status word (an integer 0..15), or a discrete input or coil of
// its own ({ table = "discrete", address = N }).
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

void parse_axis_bits(const TomlSection& s, AxisStatusBits& bits) {
  parse_bits<AxisStatusBits>(s,
                             {{"moving", &AxisStatusBits::moving},
                              {"in_position", &AxisStatusBits::in_position},
                              {"homed", &AxisStatusBits::homed},
                              {"limit", &AxisStatusBits::limit}},
                             bits);
}

void parse_angle_range(const TomlSection& s, AxisLimits& limits) {
  limits.min_deg = *s.number("min", true);
  limits.max_deg = *s.number("max", true);
  if (limits.min_deg >= limits.max_deg) {
    s.fail_value("max", "must be > min (" + shown(limits.min_deg) + " deg) (got " +
                            shown(limits.max_deg) + ")");
  }
}

// Each limit on its own, so that every wrong one is reported.
void parse_axis_limits(const TomlSection& s, AxisLimits& limits, Problems& problems) {
  problems.check([&] { limits.continuous = s.boolean("continuous").value_or(false); });
  if (limits.continuous) {
    for (auto key : {"min", "max"}) {
      if (!s.has(key)) continue;
      problems.check([&] { s.fail_key(key, "a continuous axis has no angle limits"); });
    }
  } else {
    problems.check([&] { parse_angle_range(s, limits); });
  }
  problems.check(
      [&] { limits.max_rate_deg_s = positive_up_to(s, "max_rate", kMaxRateDegS, "deg/s"); });
  problems.check([&] {
    limits.max_acceleration_deg_s2 =
        positive_up_to(s, "max_acceleration", kMaxAccelerationDegS2, "deg/s^2");
  });
  problems.check(
      [&] { limits.in_position_deg = positive_up_to(s, "in_position", kMaxInPositionDeg, "deg"); });
}

// `rate` and `status` are optional: without a rate register the device moves at its own speed;
// without a status register the axis' bits are in the table's status word.
void parse_axis(const TomlSection& s, AxisRegisters& regs, AxisLimits& limits,
                const AxisStatusBits& table_bits, Problems& problems) {
  problems.check([&] {
    s.allow_only({"continuous", "min", "max", "max_rate", "max_acceleration", "in_position",
                  "target", "rate", "position", "status", "status_bits"});
  });
  parse_axis_limits(s, limits, problems);
  problems.check([&] {
    regs.target = parse_register(s, "target");
    require_table(s, regs.target, {Table::kHolding});
  });
  problems.check([&] {
    if (!s.has("rate")) return;
    regs.rate = parse_register(s, "rate");
    require_table(s, *regs.rate, {Table::kHolding});
  });
  problems.check([&] {
    regs.position = parse_register(s, "position");
    require_table(s, regs.position, {Table::kInput, Table::kHolding});
  });
  problems.check([&] {
    if (!s.has("status")) return;
    regs.status = parse_register(s, "status");
    require_table(s, *regs.status, {Table::kInput, Table::kHolding});
  });
  regs.status_bits = table_bits;
  problems.check([&] {
    if (const auto b = s.section("status_bits")) parse_axis_bits(*b, regs.status_bits);
  });
}

// Index of `reg` among the distinct status words, adding it when new. Two axes naming the same
// word must describe it the same way.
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

void parse_timing(const TomlSection& s, StatusTiming& timing) {
  timing.latency = ms_in(s, "status_latency_ms", 0, kMaxLatencyMs, timing.latency);
  timing.confirm_timeout = ms_in(s, "confirm_timeout_ms", 1, kMaxTimeoutMs, timing.confirm_timeout);
  if (timing.confirm_timeout <= timing.latency) {
    s.fail_key("confirm_timeout_ms", "must be longer than status_latency_ms (" +
                                         std::to_string(timing.latency.count()) + " ms)");
  }
}

// A stop is confirmed only by a status read after the latency: a shorter stop timeout could
// never confirm one.
std::chrono::milliseconds parse_stop_timeout(const TomlSection& s, const StatusTiming& timing,
                                             std::chrono::milliseconds fallback) {
  const auto timeout = ms_in(s, "stop_timeout_ms", 1, kMaxTimeoutMs, fallback);
  if (timeout <= timing.latency) {
    s.fail_key("stop_timeout_ms", "must be longer than status_latency_ms (" +
                                      std::to_string(timing.latency.count()) + " ms)");
  }
  return timeout;
}

// [turntable.watchdog]: the counter register the Heartbeat writes (1..65535, raw) and the
// device's period.
WatchdogProfile parse_watchdog(const TomlSection& s) {
  s.allow_only({"register", "period_ms"});
  WatchdogProfile w;
  w.counter = parse_register(s, "register");
  require_table(s, w.counter, {Table::kHolding});
  const ValueType type = w.counter.format.type;
  if (type != ValueType::kUInt16 && type != ValueType::kUInt32 && type != ValueType::kInt32) {
    s.fail(w.counter.line, w.counter.name +
                               ": must be uint16, uint32 or int32 (the counter "
                               "runs to 65535)");
  }
  if (w.counter.format.scale != 1.0 || w.counter.format.offset != 0.0) {
    s.fail(w.counter.line, w.counter.name + ": the counter is written raw: no scale or offset");
  }
  w.period = ms_in(s, "period_ms", kMinWatchdogMs, kMaxWatchdogMs, w.period, true);
  return w;
}

// A command given as an output: { table = "coil"|"holding", address = N, mode = "pulse"|"level",
// pulse_ms = N }.
CommandWrite parse_command_output(const TomlSection& commands, const char* name) {
  const auto e = commands.section(name, true);
  e->allow_only({"table", "address", "type", "order", "scale", "offset", "mode", "pulse_ms"});
  CommandWrite w;
  w.output = parse_register(commands, name, /*own_keys=*/true);
  require_table(commands, w.output, {Table::kCoil, Table::kHolding});
  const std::string mode = e->string("mode").value_or("pulse");
  if (mode == "level") {
    if (std::string_view(name) != "enable") {
      e->fail_key("mode", "\"level\" is for enable only (held at 1 while enabled, 0 to disable)");
    }
    if (e->has("pulse_ms")) e->fail_key("pulse_ms", "is for mode = \"pulse\", not \"level\"");
    w.kind = CommandWrite::Kind::kLevel;
  } else if (mode == "pulse") {
    w.kind = CommandWrite::Kind::kPulse;
    if (e->has("pulse_ms")) w.pulse = ms_in(*e, "pulse_ms", 1, kMaxLatencyMs, {});
  } else {
    e->fail_key("mode", "must be \"pulse\" or \"level\", not '" + mode + "'");
  }
  return w;
}

// Each command a code for the command register (an integer, as a vendor's command word takes
// it) or an output of its own (a PLC's coils). Without the section every command is a code.
void parse_commands(const TomlSection& s, TurntableProfile& t, bool has_command_register,
                    Problems& problems) {
  const CommandCodes defaults;
  const std::array<int, 6> codes{defaults.enable, defaults.disable, defaults.home,
                                 defaults.move,   defaults.stop,    defaults.reset};
  for (std::size_t i = 0; i < 6; ++i) {
    t.commands[i] = CommandWrite{};
    t.commands[i].code = codes[i];
  }
  const auto c = s.section("commands");
  if (c) {
    problems.check([&] { c->allow_only({"enable", "disable", "home", "move", "stop", "reset"}); });
  }
  std::vector<int> seen;
  for (std::size_t i = 0; i < 6; ++i) {
    const char* name = kCommandNames[i].data();
    problems.check([&] {
      CommandWrite& w = t.commands[i];
      const auto k = static_cast<TableCommand>(i);
      const bool given = c && c->has(name);
      const int line = given ? c->key_line(name) : c ? c->line() : s.line();
      if (given && c->table().get(name)->is_table()) {
        w = parse_command_output(*c, name);
        return;
      }
      if (k == TableCommand::kDisable &&
          t.command_of(TableCommand::kEnable).kind == CommandWrite::Kind::kLevel) {
        if (given) {
          c->fail_key(name,
                      "is the level enable output set to 0 (enable has mode = \"level\"): "
                      "leave it out");
        }
        w = t.command_of(TableCommand::kEnable);
        w.on = false;
        return;
      }
      if (given) w.code = int_in(*c, name, 0, 65535, true, 0);
      if (!has_command_register) {
        s.fail(line, "turntable.commands." + std::string(name) +
                         ": a command code needs turntable.registers.command; without one, "
                         "give it as an output, { table = \"coil\", address = N }");
      }
      if (std::find(seen.begin(), seen.end(), w.code) != seen.end()) {
        c->fail_key(name, "command value " + std::to_string(w.code) + " is used twice");
      }
      seen.push_back(w.code);
    });
  }
}

// `command` is needed only by commands given as codes, `status` only by flags given as bits.
void parse_turntable_registers(const TomlSection& s, TurntableProfile& t, Problems& problems) {
  const auto regs = s.section("registers", true);
  regs->allow_only({"command", "status", "fault_code"});
  problems.check([&] {
    if (!regs->has("command")) return;
    t.command = parse_register(*regs, "command");
    // The first thing a lab with a PLC's coils tries (issue 32): say where coils go.
    if (t.command->table == Table::kCoil) {
      regs->fail(t.command->line, t.command->name +
                                      ": must be in the holding table; a table whose commands "
                                      "are coils gives each in [turntable.commands], as "
                                      "home = { table = \"coil\", address = N }");
    }
    require_table(*regs, *t.command, {Table::kHolding});
  });
  problems.check([&] {
    if (!regs->has("status")) return;
    t.status = parse_register(*regs, "status");
    require_table(*regs, *t.status, {Table::kInput, Table::kHolding});
  });
  problems.check([&] {
    if (!regs->has("fault_code")) return;
    t.fault_code = parse_register(*regs, "fault_code");
    require_table(*regs, *t.fault_code, {Table::kInput, Table::kHolding});
  });
}

TurntableProfile parse_turntable(const TomlSection& s, const std::string& file,
                                 Problems& problems) {
  TurntableProfile t;
  problems.check([&] {
    s.allow_only({"registers", "commands", "status_bits", "axis_status_bits", "axes",
                  "status_latency_ms", "confirm_timeout_ms", "stop_timeout_ms", "watchdog"});
  });
  problems.check([&] { parse_turntable_registers(s, t, problems); });
  problems.check([&] { parse_timing(s, t.timing); });
  problems.check([&] { t.stop_timeout = parse_stop_timeout(s, t.timing, t.stop_timeout); });
  problems.check([&] {
    if (const auto w = s.section("watchdog")) t.watchdog = parse_watchdog(*w);
  });
  problems.check([&] {
    const auto regs = s.section("registers");
    parse_commands(s, t, regs && regs->has("command"), problems);
  });
  problems.check([&] {
    if (const auto b = s.section("status_bits")) {
      parse_bits<StatusBits>(*b,
                             {{"enabled", &StatusBits::enabled},
                              {"fault", &StatusBits::fault},
                              {"estop", &StatusBits::estop}},
                             t.status_bits);
    }
  });
  AxisStatusBits table_bits;
  problems.check([&] {
    if (const auto b = s.section("axis_status_bits")) parse_axis_bits(*b, table_bits);
  });
  problems.check([&] {
    const auto axes = s.section("axes", true);
    axes->allow_only({"phi", "gamma", "theta"});
    for (std::size_t i = 0; i < 3; ++i) {
      problems.check([&] {
        parse_axis(*axes->section(kAxisNames[i], true), t.axes[i], t.limits[i], table_bits,
                   problems);
      });
    }
  });
  // Only from axes that parsed: a failed one would hold default bits.
  if (problems.empty()) derive_status(t, file, problems);
  return t;
}

KinematicChain parse_kinematics(const TomlSection& s) {
  s.allow_only({"outer", "middle", "inner"});
  KinematicChain chain;
  const std::array<const char*, 3> keys{"outer", "middle", "inner"};
  for (std::size_t i = 0; i < 3; ++i) {
    if (const auto text = s.string(keys[i])) {
      const auto link = parse_chain_link(*text);
      if (!link) s.fail_key(keys[i], "must be a sensor axis with a sign: +x, -x, +y, -y, +z, -z");
      chain.links[i] = *link;
    }
  }
  return chain;
}

MagnetometerProfile parse_magnetometer(const TomlSection& s) {
  MagnetometerProfile m;
  const std::string kind = *s.string("kind", true);
  if (kind == "modbus") {
    s.allow_only({"kind", "unit_id", "sample_timeout_ms", "registers", "max_sample_std_nT"});
    ModbusMagnetometerProfile p;
    if (s.has("unit_id")) p.unit_id = int_in(s, "unit_id", 0, 247, true, 1);
    p.sample_timeout = ms_in(s, "sample_timeout_ms", 1, kMaxTimeoutMs, p.sample_timeout);
    const auto regs = s.section("registers", true);
    regs->allow_only({"x", "y", "z", "temperature", "sample_counter"});
    const std::array<const char*, 3> axes{"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
      p.field[i] = parse_register(*regs, axes[i]);
      require_table(*regs, p.field[i], {Table::kInput, Table::kHolding});
    }
    if (regs->has("temperature")) {
      p.temperature = parse_register(*regs, "temperature");
      require_table(*regs, *p.temperature, {Table::kInput, Table::kHolding});
    }
    if (regs->has("sample_counter")) {
      p.sample_counter = parse_register(*regs, "sample_counter");
      require_table(*regs, *p.sample_counter, {Table::kInput, Table::kHolding});
      const ValueType t = p.sample_counter->format.type;
      if (t != ValueType::kUInt16 && t != ValueType::kUInt32) {
        regs->fail(p.sample_counter->line, p.sample_counter->name + ": must be uint16 or uint32");
      }
    }
    m.kind = std::move(p);
  } else if (kind == "serial") {
    s.allow_only({"kind", "device", "baud", "parity", "data_bits", "stop_bits", "pattern", "scale",
                  "read_timeout_ms", "max_sample_std_nT"});
    SerialLineMagnetometerProfile p;
    p.line = parse_line(s, "");
    p.pattern = *s.string("pattern", true);
    try {
      LinePattern check(p.pattern);
    } catch (const std::invalid_argument& e) {
      s.fail_key("pattern", e.what());
    }
    p.scale = s.number("scale").value_or(1.0);
    if (!(std::abs(p.scale) >= kMinScale && std::abs(p.scale) <= kMaxScale))
      s.fail_key("scale", "must be non-zero and within 1e-9 .. 1e9 in magnitude");
    p.read_timeout = ms_in(s, "read_timeout_ms", 1, kMaxTimeoutMs, p.read_timeout);
    m.kind = std::move(p);
  } else {
    s.fail_key("kind", "must be \"modbus\" or \"serial\", not '" + kind + "'");
  }
  m.max_sample_std_nT = s.number("max_sample_std_nT");
  if (m.max_sample_std_nT && !(*m.max_sample_std_nT > 0)) {
    s.fail_key("max_sample_std_nT", "must be above 0 (nT)");
  }
  return m;
}

FixtureProfile parse_fixture(const TomlSection& s) {
  s.allow_only({"outputs"});
  FixtureProfile f;
  if (const auto outputs = s.section("outputs")) {
    for (const auto& name : outputs->keys()) {
      const int coil = int_in(*outputs, name, 0, 65535, true, 0);
      for (const auto& [other, address] : f.outputs) {
        if (address == coil) {
          outputs->fail_key(name, "coil " + std::to_string(coil) + " is already '" + other + "'");
        }
      }
      f.outputs[name] = coil;
    }
  }
  return f;
}

// lab_field = [x, y, z]; lab_field_uncertainty = N (every axis) or [ux, uy, uz], nT, 1 sigma.
SiteField parse_site(const TomlSection& s) {
  s.allow_only({"lab_field", "lab_field_uncertainty"});
  SiteField site;
  site.line = s.key_line("lab_field");
  const auto field = s.numbers<3>("lab_field");
  if (!field) s.fail(s.line(), "site: missing required key 'site.lab_field' ([x, y, z] in nT)");
  site.lab_field_nT = {(*field)[0], (*field)[1], (*field)[2]};
  if (!site.lab_field_nT.allFinite() || site.lab_field_nT.norm() < 1000.0) {
    s.fail_key("lab_field", "must be the lab's field in nT (|B| of at least 1000 nT)");
  }
  const toml::node* u = s.table().get("lab_field_uncertainty");
  if (u && u->is_array()) {
    const auto each = *s.numbers<3>("lab_field_uncertainty");
    site.uncertainty_nT = {each[0], each[1], each[2]};
  } else if (u) {
    site.uncertainty_nT.setConstant(*s.number("lab_field_uncertainty"));
  }
  if (!(site.uncertainty_nT.array() >= 0).all() || !site.uncertainty_nT.allFinite()) {
    s.fail_key("lab_field_uncertainty", "must be zero or positive (nT, 1 sigma)");
  }
  return site;
}

// Two entries of one table sharing an address would make the map ambiguous.
void check_overlaps(const RigProfile& p, const std::string& file) {
  auto regs = p.all_registers();
  std::sort(regs.begin(), regs.end(), [](const Register* a, const Register* b) {
    return std::pair(a->table, a->address) < std::pair(b->table, b->address);
  });
  for (std::size_t i = 1; i < regs.size(); ++i) {
    const Register& a = *regs[i - 1];
    const Register& b = *regs[i];
    if (a.table == b.table && a.address + a.count() > b.address) {
      const Register& later = a.line > b.line ? a : b;
      const Register& earlier = a.line > b.line ? b : a;
      throw ProfileError(file, later.line,
                         later.name + " overlaps " + earlier.name + " (" +
                             std::string(to_string(b.table)) + " register " +
                             std::to_string(b.address) + ")");
    }
  }
}

}  // namespace

RigProfile parse_profile(const std::string& text, const std::string& source_name) {
  const toml::table root = detail::parse_toml(text, source_name);
  const TomlSection s(root, "", source_name);
  RigProfile p;
  p.source = source_name;
  p.text = text;
  Problems problems;
  problems.check([&] {
    s.allow_only(
        {"name", "connection", "turntable", "kinematics", "magnetometer", "fixture", "site"});
  });
  problems.check([&] { p.name = s.string("name").value_or("rig"); });
  problems.check([&] { p.connection = parse_connection(*s.section("connection", true)); });
  problems.check(
      [&] { p.turntable = parse_turntable(*s.section("turntable", true), source_name, problems); });
  problems.check([&] {
    if (const auto k = s.section("kinematics")) p.kinematics = parse_kinematics(*k);
  });
  problems.check([&] { p.magnetometer = parse_magnetometer(*s.section("magnetometer", true)); });
  problems.check([&] {
    if (const auto f = s.section("fixture")) p.fixture = parse_fixture(*f);
  });
  problems.check([&] {
    if (const auto site = s.section("site")) p.site = parse_site(*site);
  });
  // Overlaps only between registers that parsed: a failed one holds defaults.
  if (problems.empty()) problems.check([&] { check_overlaps(p, source_name); });
  problems.throw_if_any();
  return p;
}

RigProfile load_profile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProfileError(path.string(), 0, "cannot open the rig profile");
  return parse_profile(read_toml_text(in), path.string());
}

std::filesystem::path default_profile_path() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rig" / "default.toml";
    if (std::filesystem::exists(installed, ec)) return installed;
  }
  return RIG_SOURCE_DEFAULT_PROFILE;
}

RigProfile load_default_profile() { return load_profile(default_profile_path()); }

void apply_endpoint(RigProfile& profile, const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  auto bad = [&] { throw ProfileError("--endpoint", 0, "'" + host_port + "' is not HOST:PORT"); };
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size()) bad();
  const std::string port_text = host_port.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5) bad();
  const int port = std::stoi(port_text);
  if (port < 1 || port > 65535) bad();
  profile.connection.transport = TcpEndpoint{host_port.substr(0, colon), port};
}

}  // namespace rig::drivers
