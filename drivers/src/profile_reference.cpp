// [reference_magnetometer] of a rig profile (profile_keys.h): the keys of [magnetometer], read
// by its parser, and the two of its own.
#include "profile_keys.h"

namespace rig::drivers::detail {

namespace {

constexpr const char* kPeriodKey = "period_ms";
constexpr const char* kMaxGapKey = "max_gap_s";
constexpr double kMaxGapLimitS = 3600.0;

}  // namespace

ReferenceMagnetometerProfile parse_reference(const TomlSection& s) {
  ReferenceMagnetometerProfile r;
  r.line = s.line();
  r.period = ms_in(s, kPeriodKey, 10, 60'000, r.period);
  if (s.has(kMaxGapKey)) r.max_gap_s = positive_up_to(s, kMaxGapKey, kMaxGapLimitS, "s");
  // The rest is a magnetometer's: parsed by the same parser, so that every driver and key of
  // [magnetometer] is the reference's too. The copy keeps each node's line for messages.
  toml::table sensor_keys = s.table();
  sensor_keys.erase(kPeriodKey);
  sensor_keys.erase(kMaxGapKey);
  r.sensor = parse_magnetometer(TomlSection(sensor_keys, s.path(), s.file()));
  return r;
}

}  // namespace rig::drivers::detail
