// [temperature]: the temperature points of a run and their soak rule (procedure.h,
// TemperaturePlan; issue 31).
#include <cmath>

#include "parse_parts.h"

namespace rig::procedures::internal {

namespace {

constexpr double kMinPointC = -100.0;
constexpr double kMaxPointC = 200.0;

}  // namespace

void read_temperature(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("temperature");
  if (!table) return;
  Fields fields(*table, "temperature", top.problems());
  TemperaturePlan t;
  t.line = fields.line();
  procedure.lines["temperature"] = t.line;
  const toml::node* node = fields.node("points");
  const toml::array* points = node ? node->as_array() : nullptr;
  if (!points || points->empty()) {
    fields.error("points", "must be a non-empty array of temperatures in C, e.g. [-20, 20, 60]");
  } else {
    for (const toml::node& item : *points) {
      const auto v = item.value<double>();
      if (!v || !(*v >= kMinPointC && *v <= kMaxPointC)) {
        fields.error("points", "must hold numbers from -100 to 200 C");
        break;
      }
      for (double other : t.points_c) {
        if (other == *v) fields.error("points", "repeats " + std::to_string(*v) + " C");
      }
      t.points_c.push_back(*v);
    }
  }
  if (const toml::table* soak = fields.table("soak")) {
    Fields rule(*soak, "temperature.soak", top.problems());
    if (auto within = rule.number("within_C")) {
      if (!(*within > 0 && *within <= 10))
        rule.error("within_C", "must be above 0 and at most 10 C");
      else
        t.within_c = *within;
    }
    if (auto minutes = rule.number("for_min")) {
      if (!(*minutes >= 0 && *minutes <= 1440))
        rule.error("for_min", "must be from 0 to 1440 min");
      else
        t.hold = std::chrono::seconds(std::llround(*minutes * 60.0));
    }
    rule.finish();
  }
  if (auto minutes = fields.number("timeout_min")) {
    if (!(*minutes > 0 && *minutes <= 10080))
      fields.error("timeout_min", "must be above 0 and at most 10080 min (a week)");
    else
      t.timeout = std::chrono::seconds(std::llround(*minutes * 60.0));
  }
  fields.finish();
  procedure.temperature = std::move(t);
}

}  // namespace rig::procedures::internal
