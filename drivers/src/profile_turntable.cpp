// [turntable] of a rig profile: its registers, axes and limits, timing, watchdog and commands
// (profile_keys.h; the status flags are profile_status.cpp's).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "profile_keys.h"
#include "rig/drivers/spelling.h"

namespace rig::drivers::detail {

namespace {

// Physical bounds: no turntable this software drives comes near them, so a value beyond is a
// typo (a missing decimal point, a value in the wrong unit), refused before it reaches a device.
constexpr double kMaxRateDegS = 3600.0;  // ten turns a second
constexpr double kMaxAccelerationDegS2 = 1e5;
constexpr double kMaxInPositionDeg = 10.0;  // a window wider than this is not "in position"
constexpr long long kMaxLatencyMs = 60'000;
// The heartbeat writes every period / 4: below 20 ms that is faster than a Modbus exchange.
constexpr long long kMinWatchdogMs = 20;
constexpr long long kMaxWatchdogMs = 60'000;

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

}  // namespace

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
      parse_table_bits(*b, t.status_bits);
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

}  // namespace rig::drivers::detail
