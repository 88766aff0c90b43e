#include "rig/procedures/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "batch_timing.h"
#include "design_check.h"
#include "parse_parts.h"
#include "phase_order.h"
#include "revisit_plan.h"
#include "rig/procedures/generators.h"
#include "rig/procedures/ordering.h"
#include "rig/procedures/plane_scan.h"
#include "rig/procedures/revisits.h"
#include "temperature_plan.h"

namespace rig::procedures {

namespace {

// A sphere direction further than this from its target is reported (the limits forbid it).
constexpr double kSphereWarning_deg = 1.0;
// Below this share of reachable directions the cover is worth a warning.
constexpr double kSphereSmallShare = 0.5;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::vector<PlannedAttitude> resolve_sphere(const SphereGenerator& generator,
                                            const Procedure& procedure,
                                            const drivers::RigProfile& profile,
                                            internal::Problems& warnings) {
  const SphereCover cover = sphere_cover(generator, procedure.lab_field.direction(), profile);
  if (cover.worst_error_deg > kSphereWarning_deg) {
    warnings.add(generator.line, "sphere cover: rig '" + profile.name + "' cannot reach " +
                                     std::to_string(generator.count) +
                                     " distinct directions within "
                                     "its limits; the worst is " +
                                     number(std::round(cover.worst_error_deg * 10) / 10) +
                                     " degrees off");
  } else if (cover.reachable_fraction < kSphereSmallShare) {
    warnings.add(generator.line, "sphere cover: rig '" + profile.name +
                                     "' can show the field "
                                     "from only about " +
                                     number(std::round(cover.reachable_fraction * 100)) +
                                     "% of the sphere's directions within its limits");
  }
  return cover.attitudes;
}

std::vector<PlannedAttitude> resolve_plane_scan(const PlaneScanGenerator& generator,
                                                const drivers::RigProfile& profile,
                                                internal::Problems& errors) {
  try {
    return plane_scan_attitudes(generator, profile, errors.file());
  } catch (const ProcedureError& e) {
    for (const Diagnostic& d : e.problems()) errors.add(d.line, d.message);
    return {};
  }
}

// A generator's attitudes and where they go: before Procedure::attitudes[position], in the
// order written (by line) among generators at the same position.
struct Generated {
  std::size_t position;
  int line;
  std::vector<PlannedAttitude> attitudes;
};

std::vector<PlannedAttitude> resolve(const Procedure& procedure, const drivers::RigProfile& profile,
                                     internal::Problems& errors, internal::Problems& warnings) {
  if (!procedure.needs_profile()) return procedure.attitudes;
  std::vector<Generated> generated;
  for (const SphereGenerator& g : procedure.sphere_generators)
    generated.push_back({g.position, g.line, resolve_sphere(g, procedure, profile, warnings)});
  for (const PlaneScanGenerator& g : procedure.plane_scan_generators)
    generated.push_back({g.position, g.line, resolve_plane_scan(g, profile, errors)});
  std::stable_sort(generated.begin(), generated.end(), [](const Generated& a, const Generated& b) {
    return a.position != b.position ? a.position < b.position : a.line < b.line;
  });
  std::vector<PlannedAttitude> out;
  std::size_t next = 0;
  for (const Generated& g : generated) {
    for (; next < g.position && next < procedure.attitudes.size(); ++next)
      out.push_back(procedure.attitudes[next]);
    out.insert(out.end(), g.attitudes.begin(), g.attitudes.end());
  }
  for (; next < procedure.attitudes.size(); ++next) out.push_back(procedure.attitudes[next]);
  internal::check_duplicate_labels(out, errors);
  if (procedure.holdout) {
    try {
      apply_random_holdout(out, procedure.holdout->count, procedure.holdout->seed);
    } catch (const std::invalid_argument& e) {
      errors.add(procedure.holdout->line, std::string("[holdout]: ") + e.what());
    }
  }
  return out;
}

// A plane scan is run as written: forward, then the return pass, which is what shows the
// hysteresis. Reordering it for move time would destroy that, so the two do not mix.
void check_ordering(const Procedure& procedure, internal::Problems& errors) {
  if (procedure.ordering != Ordering::kShortestTime || procedure.plane_scan_generators.empty())
    return;
  errors.add(procedure.line_of("ordering"),
             "ordering = \"shortest-time\" would reorder the plane scan of line " +
                 std::to_string(procedure.plane_scan_generators.front().line) +
                 ", which must run as written (forward, then the return pass); use "
                 "ordering = \"as-written\"");
}

void check_limits(const std::vector<PlannedAttitude>& attitudes, const drivers::RigProfile& profile,
                  internal::Problems& errors) {
  for (const PlannedAttitude& a : attitudes) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const drivers::AxisLimits& limits = profile.turntable.limits[axis];
      if (limits.allows(a.attitude[axis])) continue;
      errors.add(a.line, "attitude '" + a.label + "': " + drivers::kAxisNames[axis] + " = " +
                             number(a.attitude[axis]) + " is outside the limits of rig '" +
                             profile.name + "' (" + number(limits.min_deg) + " .. " +
                             number(limits.max_deg) + ")");
    }
  }
}

void check_fixtures(const std::vector<Phase>& phases, const drivers::RigProfile& profile,
                    internal::Problems& errors) {
  for (const Phase& phase : phases) {
    for (const auto& [output, on] : phase.fixture_outputs) {
      if (profile.fixture.outputs.contains(output)) continue;
      std::string known;
      for (const auto& [name, coil] : profile.fixture.outputs)
        known += (known.empty() ? "" : ", ") + name;
      errors.add(phase.line, "phase '" + phase.name + "': fixture output '" + output +
                                 "' is not in rig '" + profile.name +
                                 "' (it has: " + (known.empty() ? "none" : known) + ")");
    }
  }
}

void check_timeouts(const Plan& plan, const Procedure& procedure, internal::Problems& warnings) {
  const double timeout_s = static_cast<double>(procedure.sampling.settle_timeout.count()) / 1000.0;
  for (const PhasePlan& phase : plan.phases) {
    const PlanStep* worst = nullptr;
    for (const PlanStep& step : phase.steps) {
      if (!worst || step.estimate.move_s > worst->estimate.move_s) worst = &step;
    }
    if (worst && worst->estimate.move_s + worst->estimate.settle_s > timeout_s) {
      int line = procedure.line_of("sampling.settle_timeout_s");
      warnings.add(
          line ? line : worst->target.line,
          "phase '" + phase.phase.name + "': the move to '" + worst->target.label +
              "' and its settling take about " +
              number(std::round((worst->estimate.move_s + worst->estimate.settle_s) * 10) / 10) +
              " s, more than settle_timeout_s = " + number(timeout_s));
    }
  }
}

}  // namespace

PhasePlan internal::plan_phase(const Procedure& procedure,
                               const std::vector<PlannedAttitude>& attitudes, const Phase& phase,
                               const drivers::Attitude& start, const AxisLimitsSet& limits,
                               const std::optional<PlannedAttitude>& revisit) {
  PhasePlan out{phase, start, {}, {}, 0.0};
  std::vector<drivers::Attitude> angles;
  for (const PlannedAttitude& a : attitudes) angles.push_back(a.attitude);
  std::vector<std::size_t> order(attitudes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  out.as_written_move_s = path_move_time_s(angles, order, start, limits);
  if (procedure.ordering == Ordering::kShortestTime) {
    auto shortest = shortest_time_order(angles, start, limits);
    // The promise: never slower than as written by the same model.
    if (path_move_time_s(angles, shortest, start, limits) <= out.as_written_move_s)
      order = shortest;
  }
  std::vector<PlannedAttitude> ordered;
  for (std::size_t k : order) ordered.push_back(attitudes[k]);
  if (revisit) ordered = with_revisits(ordered, *revisit, procedure.revisits->every);
  out.steps = estimate_steps(ordered, start, procedure.sampling, limits);
  for (const PlanStep& step : out.steps) out.total += step.estimate;
  return out;
}

TimeEstimate& TimeEstimate::operator+=(const TimeEstimate& other) noexcept {
  move_s += other.move_s;
  settle_s += other.settle_s;
  sample_s += other.sample_s;
  soak_s += other.soak_s;
  switch_s += other.switch_s;
  return *this;
}

double scaled_estimate_s(double estimate_s, double done_measured_s, double done_estimate_s) {
  const double pace =
      done_estimate_s > 0 ? std::clamp(done_measured_s / done_estimate_s, 0.25, 4.0) : 1.0;
  return estimate_s * pace;
}

std::vector<PlanStep> estimate_steps(const std::vector<PlannedAttitude>& attitudes,
                                     const drivers::Attitude& start, const SamplingRule& sampling,
                                     const AxisLimitsSet& limits) {
  const double settle_s = static_cast<double>(sampling.settle_time.count()) / 1000.0;
  const double sample_s = sampling.samples_per_attitude / sampling.rate_hz;
  std::vector<PlanStep> steps;
  drivers::Attitude at = start;
  for (const PlannedAttitude& a : attitudes) {
    const drivers::Attitude commanded = commanded_target(at, a.attitude, limits);
    steps.push_back({a, commanded, {move_time_s(at, a.attitude, limits), settle_s, sample_s}});
    at = commanded;
  }
  return steps;
}

std::vector<PlannedAttitude> resolve_attitudes(const Procedure& procedure,
                                               const drivers::RigProfile& profile) {
  internal::Problems errors(procedure.source.string());
  internal::Problems warnings(procedure.source.string());
  auto out = resolve(procedure, profile, errors, warnings);
  errors.throw_if_any();
  return out;
}

// The paired models fit the session's reading_pairs (db/): carrier steps matched by label with
// reference steps. Without both phases such a run ends with nothing to fit; a warning, not an
// error, because collecting the steps to fit later (rig fit --model attitude) is legitimate.
void check_phases_for_model(const Procedure& procedure, internal::Problems& warnings) {
  const solver::Model model = procedure.fit.model;
  if (model != solver::Model::kAffine && model != solver::Model::kScalar) return;
  bool reference = false, carrier = false;
  std::string names;
  for (const Phase& phase : procedure.phases) {
    reference = reference || phase.name == "reference";
    carrier = carrier || phase.name == "carrier";
    names += (names.empty() ? "'" : ", '") + phase.name + "'";
  }
  if (reference && carrier) return;
  const int line = procedure.fit_model_line();
  warnings.add(line, "model " + std::string(solver::to_string(model)) +
                         " pairs a 'reference' phase with a 'carrier' phase, and this procedure "
                         "has " +
                         names +
                         ": the run will have nothing to fit; name the phases "
                         "so, or fit one phase against the lab field with model = \"attitude\"");
}

// The attitude model and a composed correction fit against the lab field in nT, which the
// procedure cannot give: without the profile's [site] or a session to estimate it from, the run
// would end with nothing to fit against.
void check_lab_field_source(const Procedure& procedure, const drivers::RigProfile& profile,
                            internal::Problems& errors) {
  const bool attitude = procedure.fit.model == solver::Model::kAttitude;
  const bool compose = procedure.fit_sources.compose.has_value();
  if ((!attitude && !compose) || profile.site || procedure.fit_sources.lab_field_from) return;
  const int line = procedure.fit_model_line();
  errors.add(line, std::string(attitude ? "model attitude" : "compose") +
                       " fits against the lab field, and rig '" + profile.name +
                       "' states none: add [site] lab_field to the profile, or lab_field_from = "
                       "SESSION to [fit]");
}

PlanOutcome check_plan(const Procedure& procedure, const drivers::RigProfile& profile) {
  const std::string file = procedure.source.string();
  internal::Problems errors(file);
  internal::Problems warnings(file);
  Plan plan;
  plan.procedure_name = procedure.name;
  plan.procedure_file = file;
  plan.profile_name = profile.name;
  plan.ordering = procedure.ordering;
  plan.phase_order = procedure.phase_order;
  check_ordering(procedure, errors);
  plan.attitudes = resolve(procedure, profile, errors, warnings);
  check_limits(plan.attitudes, profile, errors);
  check_fixtures(procedure.phases, profile, errors);
  check_phases_for_model(procedure, warnings);
  check_lab_field_source(procedure, profile, errors);
  internal::check_phase_order(procedure, profile, errors);
  plan.design = internal::check_design(procedure, plan.attitudes, profile, errors, warnings);
  const auto revisit = internal::revisit_attitude(procedure, plan.attitudes, errors);
  if (errors.empty()) {
    const AxisLimitsSet& limits = profile.turntable.limits;
    drivers::Attitude at{};  // home
    for (const Phase& phase : procedure.phases) {
      // Per attitude, the first phase's tour is every phase's (plan_phase_order).
      if (procedure.phase_order == PhaseOrder::kPerAttitude && !plan.phases.empty()) break;
      plan.phases.push_back(
          internal::plan_phase(procedure, plan.attitudes, phase, at, limits, revisit));
      if (!plan.phases.back().steps.empty()) at = plan.phases.back().steps.back().commanded;
    }
    internal::plan_phase_order(procedure, profile, plan);
    for (const PhasePlan& phase : plan.phases) plan.total += phase.total;
    if (revisit) plan.revisits = internal::summarise_revisits(*revisit, procedure, plan.phases);
    check_timeouts(plan, procedure, warnings);
    internal::plan_temperature(procedure, profile, plan, errors, warnings);
    internal::plan_batch_sampling(procedure, profile, plan, warnings);
  }
  PlanOutcome outcome;
  outcome.errors = errors.list();
  outcome.warnings = warnings.list();
  if (errors.empty()) {
    plan.warnings = outcome.warnings;
    outcome.plan = std::move(plan);
  }
  return outcome;
}

Plan plan(const Procedure& procedure, const drivers::RigProfile& profile) {
  PlanOutcome outcome = check_plan(procedure, profile);
  if (!outcome.errors.empty()) throw ProcedureError(outcome.errors);
  return std::move(*outcome.plan);
}

std::string format_duration(double seconds) {
  char buffer[64];
  if (seconds < 60) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else {
    const long long total = std::llround(seconds);
    const long long h = total / 3600, m = total / 60 % 60, s = total % 60;
    if (h > 0)
      std::snprintf(buffer, sizeof buffer, "%lld h %02lld min %02lld s", h, m, s);
    else
      std::snprintf(buffer, sizeof buffer, "%lld min %02lld s", m, s);
  }
  return buffer;
}

}  // namespace rig::procedures
