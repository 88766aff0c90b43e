// parse_procedure(): [[attitude]], [[generate]] and [holdout].
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "parse_parts.h"
#include "rig/db/label_rule.h"
#include "rig/procedures/generators.h"

namespace rig::procedures::internal {

namespace {

constexpr std::int64_t kMaxSphereCount = 1000;
constexpr std::size_t kMaxAttitudes = 10000;
// Plane-scan steps: a finer one than this is beyond any table's repeatability; a half turn or
// more per step is not a scan (and the table takes a continuous axis the shorter way round, so
// a step of 180 might not even turn it the written way).
constexpr double kMinScanStep_deg = 0.1;
constexpr double kMaxScanStep_deg = 180.0;

// An attitude angle: beyond ten turns it is a typing mistake, and 1e308 would be "planned" on
// rotations the table never makes (cos and sin of it are noise).
constexpr double kMaxAngle_deg = 3600.0;

std::optional<double> read_angle(Fields& fields, std::string_view key, bool required = false) {
  const auto value = fields.number(key, required);
  if (value && std::abs(*value) > kMaxAngle_deg) {
    fields.error(key, "must be within +-3600 degrees");
    return std::nullopt;
  }
  return value;
}

std::optional<solver::ReadingSet> read_set(Fields& fields) {
  const auto text = fields.string("set");
  if (!text) return solver::ReadingSet::kFit;
  if (auto set = solver::reading_set_from_string(*text)) return set;
  fields.error("set", "must be \"fit\" or \"test\", not \"" + *text + "\"");
  return std::nullopt;
}

std::string read_prefix(Fields& fields, const char* fallback) {
  const auto prefix = fields.string("prefix");
  if (!prefix) return fallback;
  if (const auto problem = db::label_problem(*prefix)) fields.error("prefix", *problem);
  return *prefix;
}

void read_explicit(Fields& fields, Procedure& procedure) {
  PlannedAttitude attitude;
  attitude.line = fields.line();
  if (auto label = fields.string("label", true)) {
    if (const auto problem = db::label_problem(*label)) fields.error("label", *problem);
    attitude.label = *label;
  }
  bool ok = !attitude.label.empty();
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto value = read_angle(fields, drivers::kAxisNames[axis], true);
    ok = ok && value.has_value();
    if (value) attitude.attitude[axis] = *value;
  }
  const auto set = read_set(fields);
  fields.finish();
  if (ok && set) {
    attitude.set = *set;
    procedure.attitudes.push_back(std::move(attitude));
  }
}

// A grid axis: a fixed number, or { from, to, step }.
std::optional<AxisRange> read_axis_range(Fields& fields, const char* axis) {
  const toml::node* node = fields.node(axis);
  if (!node) return AxisRange{0.0, 0.0, 1.0};  // an axis not given stays at 0
  if (node->is_integer() || node->is_floating_point()) {
    const auto value = read_angle(fields, axis);
    if (!value) return std::nullopt;
    return AxisRange{*value, *value, 1.0};
  }
  const toml::table* table = node->as_table();
  if (!table) {
    fields.error(axis, "must be a number or { from = .., to = .., step = .. }");
    return std::nullopt;
  }
  Fields range(*table, fields.full(axis), fields.problems());
  const auto from = read_angle(range, "from", true);
  const auto to = read_angle(range, "to", true);
  const auto step = range.number("step", true);
  range.finish();
  if (!from || !to || !step) return std::nullopt;
  if (*step <= 0) {
    range.error("step", "must be above 0");
    return std::nullopt;
  }
  if (*to < *from) {
    range.error("to", "must be at least 'from'");
    return std::nullopt;
  }
  return AxisRange{*from, *to, *step};
}

void read_grid(Fields& fields, Procedure& procedure) {
  std::array<AxisRange, 3> ranges;
  bool ok = true;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto range = read_axis_range(fields, drivers::kAxisNames[axis]);
    ok = ok && range.has_value();
    if (range) ranges[axis] = *range;
  }
  const std::string prefix = read_prefix(fields, "g");
  const auto set = read_set(fields);
  if (!ok || !set) return;
  double count = 1;
  for (const AxisRange& r : ranges)
    count *= std::floor((r.to_deg - r.from_deg) / r.step_deg + 1e-9) + 1;
  if (count > static_cast<double>(kMaxAttitudes)) {
    // A count beyond an integer's range is said as it is, not cast (issue 24: "grid of
    // -9223372036854775808 attitudes").
    char shown[32];
    std::snprintf(shown, sizeof shown, count < 1e15 ? "%.0f" : "%.3g", count);
    fields.problems().add(fields.line(), "grid of " + std::string(shown) + " attitudes: at most " +
                                             std::to_string(kMaxAttitudes));
    return;
  }
  for (auto& a : grid_attitudes(ranges, prefix, *set, fields.line()))
    procedure.attitudes.push_back(std::move(a));
}

void read_sphere(Fields& fields, Procedure& procedure) {
  SphereGenerator generator;
  generator.line = fields.line();
  generator.position = procedure.attitudes.size();
  const auto count = fields.integer("count", true);
  generator.prefix = read_prefix(fields, "s");
  const auto set = read_set(fields);
  if (!count || !set) return;
  if (*count < 1 || *count > kMaxSphereCount) {
    fields.error("count", "must be 1 .. " + std::to_string(kMaxSphereCount));
    return;
  }
  generator.count = static_cast<int>(*count);
  generator.set = *set;
  procedure.sphere_generators.push_back(std::move(generator));
}

// `axes = ["x", "y", "z"]`: sensor axes, each once; absent: all three in that order.
std::optional<std::string> read_scan_axes(Fields& fields) {
  const toml::node* node = fields.node("axes");
  if (!node) return std::string("xyz");
  const toml::array* array = node->as_array();
  if (!array || array->empty()) {
    fields.error("axes", "must be a non-empty array of \"x\", \"y\" and \"z\"");
    return std::nullopt;
  }
  std::string axes;
  for (const toml::node& item : *array) {
    const toml::value<std::string>* text = item.as_string();
    if (!text || text->get().size() != 1 ||
        std::string_view("xyz").find(text->get()[0]) == std::string_view::npos) {
      fields.error("axes", "entries must be \"x\", \"y\" or \"z\" (sensor axes)");
      return std::nullopt;
    }
    const char axis = text->get()[0];
    if (axes.find(axis) != std::string::npos) {
      fields.error("axes", std::string("repeats \"") + axis + "\": each axis is scanned once");
      return std::nullopt;
    }
    axes += axis;
  }
  return axes;
}

// `step`: kMinScanStep_deg .. below kMaxScanStep_deg, and a whole number of steps per turn.
std::optional<double> read_scan_step(Fields& fields) {
  const auto step = fields.number("step");
  if (!step)
    return fields.has("step") ? std::nullopt : std::optional(PlaneScanGenerator{}.step_deg);
  if (*step < kMinScanStep_deg || *step >= kMaxScanStep_deg) {
    fields.error("step", "must be at least 0.1 and below 180 degrees");
    return std::nullopt;
  }
  const double steps = 360.0 / *step;
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    char count[32];
    std::snprintf(count, sizeof count, "%.4g", steps);
    fields.error("step", std::string("must divide 360 degrees into a whole number of steps "
                                     "(e.g. 30, 15, 7.5): 360 / step = ") +
                             count);
    return std::nullopt;
  }
  return *step;
}

void read_plane_scan(Fields& fields, Procedure& procedure) {
  PlaneScanGenerator generator;
  generator.line = fields.line();
  generator.position = procedure.attitudes.size();
  const auto step = read_scan_step(fields);
  const auto axes = read_scan_axes(fields);
  if (auto backward = fields.boolean("backward")) generator.backward = *backward;
  const auto set = read_set(fields);
  if (!step || !axes || !set) return;
  generator.step_deg = *step;
  generator.axes = *axes;
  generator.set = *set;
  procedure.plane_scan_generators.push_back(std::move(generator));
}

// Attitudes the parser knows of, generated ones that plan() resolves included.
std::size_t attitude_count(const Procedure& procedure) {
  std::size_t count = procedure.attitudes.size();
  for (const SphereGenerator& g : procedure.sphere_generators)
    count += static_cast<std::size_t>(g.count);
  for (const PlaneScanGenerator& g : procedure.plane_scan_generators)
    count += static_cast<std::size_t>(g.points_per_axis()) * g.axes.size();
  return count;
}

void read_generator(Fields& fields, Procedure& procedure) {
  const auto kind = fields.string("kind", true);
  if (!kind) {
    fields.finish();
    return;
  }
  if (*kind == "paper") {
    for (auto& a : paper_attitudes(fields.line())) procedure.attitudes.push_back(std::move(a));
  } else if (*kind == "sphere") {
    read_sphere(fields, procedure);
  } else if (*kind == "grid") {
    read_grid(fields, procedure);
  } else if (*kind == "plane-scan") {
    read_plane_scan(fields, procedure);
  } else {
    fields.error(
        "kind", "must be \"paper\", \"sphere\", \"grid\" or \"plane-scan\", not \"" + *kind + "\"");
    return;  // its other keys mean nothing without a kind
  }
  fields.finish();
}

void read_holdout(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("holdout");
  if (!table) return;
  Fields fields(*table, "holdout", top.problems());
  procedure.lines["holdout"] = fields.line();
  const auto count = fields.integer("random", true);
  const auto seed = fields.integer("seed");
  fields.finish();
  if (!count) return;
  if (*count < 0) {
    fields.error("random", "must be at least 0");
    return;
  }
  procedure.holdout = RandomHoldout{static_cast<int>(std::min<std::int64_t>(*count, 1 << 20)),
                                    static_cast<std::uint64_t>(seed.value_or(0)), fields.line()};
}

}  // namespace

void read_attitudes(Fields& top, Procedure& procedure) {
  // Two arrays of tables, interleaved in the file: visit them by line so that "as written"
  // means the order on the page.
  std::vector<std::pair<int, std::pair<const toml::table*, bool>>> items;
  for (const toml::table* t : top.tables("attitude")) items.push_back({line_of(*t), {t, false}});
  for (const toml::table* t : top.tables("generate")) items.push_back({line_of(*t), {t, true}});
  std::stable_sort(items.begin(), items.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t index[2] = {0, 0};
  for (const auto& [line, item] : items) {
    const auto [table, generator] = item;
    const std::string path =
        (generator ? "generate[" : "attitude[") + std::to_string(++index[generator ? 1 : 0]) + "]";
    Fields fields(*table, path, top.problems());
    if (generator)
      read_generator(fields, procedure);
    else
      read_explicit(fields, procedure);
  }
  if (procedure.attitudes.empty() && !procedure.needs_profile() && top.problems().empty()) {
    top.problems().add(top.line(), "no attitudes: add [[attitude]] entries or a [[generate]]");
  }
  if (attitude_count(procedure) > kMaxAttitudes) {
    top.problems().add(top.line(), "more than " + std::to_string(kMaxAttitudes) + " attitudes");
  }
  check_duplicate_labels(procedure.attitudes, top.problems());
  read_holdout(top, procedure);
  if (procedure.holdout && !procedure.needs_profile() && top.problems().empty()) {
    try {
      apply_random_holdout(procedure.attitudes, procedure.holdout->count, procedure.holdout->seed);
    } catch (const std::invalid_argument& e) {
      top.problems().add(procedure.holdout->line, std::string("[holdout]: ") + e.what());
    }
  }
}

void check_duplicate_labels(const std::vector<PlannedAttitude>& attitudes, Problems& problems) {
  std::map<std::string, int> first_line;
  for (const PlannedAttitude& a : attitudes) {
    const auto [it, inserted] = first_line.emplace(a.label, a.line);
    if (!inserted) {
      problems.add(a.line, "duplicate label '" + a.label + "' (first at line " +
                               std::to_string(it->second) + ")");
    }
  }
}

}  // namespace rig::procedures::internal
