// [chamber] of a rig profile (profile_keys.h): a thermal chamber around the sensor (issue 31).
//
//   [chamber]
//   min_C = -40, max_C = 85          # setpoints it accepts
//   ramp_C_per_min = 2.0             # its ramp limit
//   lag_s = 120, sensor_lag_s = 300  # first-order lags: air behind setpoint, sensor behind air
//   soak = { within_C = 0.2, for_min = 5 }   # default soak rule of a temperature point
//   [chamber.registers]
//   setpoint = { table = "holding", ... }   measured = { table = "input", ... }
#include <cmath>

#include "profile_keys.h"

namespace rig::drivers::detail {

namespace {

constexpr double kMaxRampCPerMin = 100.0;
constexpr double kMaxLagS = 86400.0;
constexpr double kMaxSoakMin = 1440.0;
constexpr double kMaxWithinC = 10.0;

}  // namespace

// The soak rule of a chamber or of a procedure's [temperature] (within_C, for_min).
SoakRule parse_soak(const TomlSection& s) {
  s.allow_only({"within_C", "for_min"});
  SoakRule rule;
  rule.line = s.line();
  if (s.has("within_C")) rule.within_c = positive_up_to(s, "within_C", kMaxWithinC, "C");
  if (s.has("for_min")) {
    const double min = *s.number("for_min", true);
    if (!(min >= 0.0) || min > kMaxSoakMin) {
      s.fail_value("for_min", "must be >= 0 min and at most 1440 min (got " + shown(min) + ")");
    }
    rule.hold = std::chrono::seconds(std::llround(min * 60.0));
  }
  return rule;
}

ChamberProfile parse_chamber(const TomlSection& s) {
  s.allow_only({"unit_id", "min_C", "max_C", "ramp_C_per_min", "lag_s", "sensor_lag_s", "soak",
                "registers"});
  ChamberProfile c;
  c.line = s.line();
  if (s.has("unit_id")) c.unit_id = int_in(s, "unit_id", 0, 247, true, 1);
  c.min_c = s.number("min_C").value_or(c.min_c);
  c.max_c = s.number("max_C").value_or(c.max_c);
  if (!(c.min_c < c.max_c)) s.fail_key("max_C", "must be above min_C");
  if (s.has("ramp_C_per_min"))
    c.ramp_c_per_min = positive_up_to(s, "ramp_C_per_min", kMaxRampCPerMin, "C/min");
  if (s.has("lag_s")) c.lag_s = positive_up_to(s, "lag_s", kMaxLagS, "s");
  if (s.has("sensor_lag_s")) c.sensor_lag_s = positive_up_to(s, "sensor_lag_s", kMaxLagS, "s");
  if (const auto soak = s.section("soak")) c.soak = parse_soak(*soak);
  const auto regs = s.section("registers", true);
  regs->allow_only({"setpoint", "measured"});
  c.setpoint = parse_register(*regs, "setpoint");
  require_table(*regs, c.setpoint, {Table::kHolding});
  c.measured = parse_register(*regs, "measured");
  require_table(*regs, c.measured, {Table::kInput, Table::kHolding});
  return c;
}

}  // namespace rig::drivers::detail
