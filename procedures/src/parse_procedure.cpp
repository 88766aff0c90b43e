// parse_procedure(): the top level, phases, sampling, fit options and the lab field.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "parse_parts.h"
#include "rig/drivers/toml_guard.h"
#include "rig/drivers/toml_messages.h"
#include "rig/procedures/procedure_draft.h"

namespace rig::procedures {

namespace internal {

namespace {

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(seconds * 1000.0)));
}

// The attitude model's lab field in nT is not the procedure's to give: the fit takes it from
// the rig's [site], `rig fit --lab-field` or a session's estimate. So the procedure's options are
// checked as if it were there (a placeholder, never used).
solver::FitOptions with_placeholder_lab_field(solver::FitOptions fit) {
  if (fit.model == solver::Model::kAttitude && !fit.lab_field)
    fit.lab_field = solver::LabField{solver::Vec3::UnitZ(), solver::Vec3::Zero(), "placeholder"};
  return fit;
}

void read_phase(const toml::table& table, std::size_t index, Procedure& procedure,
                Problems& problems) {
  Fields fields(table, "phase[" + std::to_string(index) + "]", problems);
  Phase phase;
  phase.line = fields.line();
  if (auto name = fields.string("name", true)) {
    if (name->empty()) fields.error("name", "must not be empty");
    for (const Phase& other : procedure.phases) {
      if (other.name == *name) {
        fields.error("name", "repeats phase '" + *name + "' of line " + std::to_string(other.line));
      }
    }
    phase.name = *name;
  }
  if (const toml::table* fixture = fields.table("fixture")) {
    Fields outputs(*fixture, fields.full("fixture"), problems);
    for (auto&& [key, node] : *fixture) {
      if (auto on = outputs.boolean(key.str())) phase.fixture_outputs[std::string(key.str())] = *on;
    }
  }
  phase.prompt = fields.string("prompt");
  if (phase.prompt && phase.prompt->empty()) fields.error("prompt", "must not be empty");
  fields.finish();
  procedure.phases.push_back(std::move(phase));
}

}  // namespace

void read_phases(Fields& top, Procedure& procedure) {
  const auto tables = top.tables("phase");
  if (tables.empty() && !top.has("phase")) {
    top.problems().add(top.line(), "missing [[phase]]: a procedure needs at least one phase");
  }
  for (std::size_t k = 0; k < tables.size(); ++k)
    read_phase(*tables[k], k + 1, procedure, top.problems());
}

void read_sampling(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("sampling");
  if (!table) return;
  Fields fields(*table, "sampling", top.problems());
  procedure.lines["sampling"] = fields.line();
  SamplingRule& rule = procedure.sampling;
  if (auto samples = fields.integer("samples")) {
    if (*samples < 1 || *samples > 100000)
      fields.error("samples", "must be 1 .. 100000");
    else
      rule.samples_per_attitude = static_cast<int>(*samples);
  }
  if (auto rate = fields.number("rate_hz")) {
    procedure.lines["sampling.rate_hz"] = fields.key_line("rate_hz");
    if (*rate <= 0 || *rate > 10000)
      fields.error("rate_hz", "must be above 0 and at most 10000");
    else
      rule.rate_hz = *rate;
  }
  if (auto settle = fields.number("settle_s")) {
    if (*settle < 0 || *settle > 3600)
      fields.error("settle_s", "must be 0 .. 3600");
    else
      rule.settle_time = to_ms(*settle);
  }
  if (auto timeout = fields.number("settle_timeout_s")) {
    procedure.lines["sampling.settle_timeout_s"] = fields.key_line("settle_timeout_s");
    if (*timeout <= 0 || *timeout > 86400)
      fields.error("settle_timeout_s", "must be above 0 and at most 86400");
    else
      rule.settle_timeout = to_ms(*timeout);
  }
  if (rule.settle_timeout < rule.settle_time) {
    fields.error(fields.has("settle_timeout_s") ? "settle_timeout_s" : "settle_s",
                 "settle_timeout_s must be at least settle_s (the dwell is part of the wait)");
  }
  if (auto stddev = fields.number("max_stddev_nT")) {
    if (*stddev <= 0)
      fields.error("max_stddev_nT", "must be above 0");
    else
      rule.max_stddev_nT = *stddev;
  }
  if (auto retries = fields.integer("retries")) {
    if (*retries < 0 || *retries > 100)
      fields.error("retries", "must be 0 .. 100");
    else
      rule.retries = static_cast<int>(*retries);
  }
  fields.finish();
}

// Session ids are checked against the store by rig::app before a run starts.
void read_fit_sources(Fields& fields, FitSources& sources) {
  for (const auto& [key, target] : {std::pair{"orthogonality_from", &sources.orthogonality_from},
                                    std::pair{"lab_field_from", &sources.lab_field_from}}) {
    if (auto id = fields.integer(key)) {
      if (*id < 1)
        fields.error(key, "must be a session id (1 or more)");
      else
        *target = *id;
    }
  }
  if (auto compose = fields.string("compose")) {
    if (*compose == "attitude")
      sources.compose = solver::Model::kAttitude;
    else if (*compose == "scalar")
      sources.compose = solver::Model::kScalar;
    else
      fields.error("compose", "must be \"attitude\" or \"scalar\", not \"" + *compose + "\"");
  }
}

void read_fit(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("fit");
  if (!table) return;
  Fields fields(*table, "fit", top.problems());
  solver::FitOptions& fit = procedure.fit;
  procedure.lines["fit"] = fields.line();
  if (auto model = fields.string("model")) {
    procedure.lines["fit.model"] = fields.key_line("model");
    if (auto parsed = solver::model_from_string(*model))
      fit.model = *parsed;
    else
      fields.error("model",
                   "must be \"affine\", \"scalar\", \"attitude\" or \"orthogonality\", not \"" +
                       *model + "\"");
  }
  if (auto loss = fields.string("loss")) {
    if (auto parsed = solver::loss_from_string(*loss))
      fit.loss = *parsed;
    else
      fields.error("loss", "must be \"l2\", \"huber\" or \"cauchy\", not \"" + *loss + "\"");
  }
  if (auto scale = fields.number("loss_scale_nT")) {
    if (*scale <= 0)
      fields.error("loss_scale_nT", "must be above 0");
    else
      fit.loss_scale_nT = *scale;
  }
  if (auto threshold = fields.number("outlier_threshold")) {
    if (*threshold <= 0)
      fields.error("outlier_threshold", "must be above 0");
    else
      fit.outlier_threshold = *threshold;
  }
  if (auto cv = fields.boolean("cross_validate")) fit.cross_validate = *cv;
  if (auto warning = fields.number("condition_warning")) {
    if (*warning < 1)
      fields.error("condition_warning", "must be at least 1");
    else
      fit.condition_warning = *warning;
  }
  read_fit_sources(fields, procedure.fit_sources);
  fields.finish();
  if (std::string error;
      fields.problems().empty() && !with_placeholder_lab_field(fit).is_valid(&error)) {
    fields.problems().add(fields.line(), "[fit]: " + error);
  }
}

void read_lab_field(Fields& top, Procedure& procedure) {
  const toml::table* table = top.table("lab_field");
  if (!table) return;
  Fields fields(*table, "lab_field", top.problems());
  if (auto inclination = fields.number("inclination_deg")) {
    if (std::abs(*inclination) > 90)
      fields.error("inclination_deg", "must be -90 .. 90");
    else
      procedure.lab_field.inclination_deg = *inclination;
  }
  if (auto declination = fields.number("declination_deg")) {
    if (std::abs(*declination) > 360)
      fields.error("declination_deg", "must be -360 .. 360");
    else
      procedure.lab_field.declination_deg = *declination;
  }
  fields.finish();
}

}  // namespace internal

namespace {

ProcedureDraft parse_draft(const std::string& text, const std::string& source_name) {
  toml::table root;
  if (const auto problem = drivers::check_toml_shape(text))
    throw ProcedureError(source_name, problem->line, problem->message);
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    // Diagnostic has no column of its own: the sentence carries it.
    const int line = static_cast<int>(e.source().begin.line);
    const int column = static_cast<int>(e.source().begin.column);
    throw ProcedureError(source_name, line,
                         drivers::plain_toml_error(e.description(), text, line, column) +
                             " (column " + std::to_string(column) + ")");
  }
  internal::Problems problems(source_name);
  internal::Fields top(root, "", problems);
  Procedure procedure;
  procedure.source = source_name;
  procedure.text = text;
  if (auto name = top.string("name", true)) {
    if (name->empty()) top.error("name", "must not be empty");
    procedure.name = *name;
    procedure.lines["name"] = top.key_line("name");
  }
  if (auto ordering = top.string("ordering")) {
    procedure.lines["ordering"] = top.key_line("ordering");
    if (*ordering == "as-written")
      procedure.ordering = Ordering::kAsWritten;
    else if (*ordering == "shortest-time")
      procedure.ordering = Ordering::kShortestTime;
    else
      top.error("ordering",
                "must be \"as-written\" or \"shortest-time\", not \"" + *ordering + "\"");
  }
  if (auto wait = top.number("database_wait_s")) {
    procedure.lines["database_wait_s"] = top.key_line("database_wait_s");
    if (!(*wait > 0 && *wait <= 86400))
      top.error("database_wait_s", "must be above 0 and at most 86400");
    else
      procedure.database_wait = std::chrono::milliseconds(std::llround(*wait * 1000));
  }
  internal::read_phases(top, procedure);
  internal::read_phase_order(top, procedure);
  internal::read_sampling(top, procedure);
  internal::read_attitudes(top, procedure);
  internal::read_fit(top, procedure);
  internal::read_lab_field(top, procedure);
  internal::read_acceptance(top, procedure);
  internal::read_temperature(top, procedure);
  internal::read_drift(top, procedure);
  top.finish();
  return {std::move(procedure), problems.list()};
}

std::string read_procedure_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProcedureError(path.string(), 0, "cannot read the procedure file");
  return drivers::read_toml_text(in);
}

}  // namespace

Procedure parse_procedure(const std::string& text, const std::string& source_name) {
  ProcedureDraft draft = parse_draft(text, source_name);
  if (!draft.problems.empty()) throw ProcedureError(std::move(draft.problems));
  return std::move(draft.procedure);
}

Procedure load_procedure(const std::filesystem::path& path) {
  Procedure procedure = parse_procedure(read_procedure_file(path), path.string());
  procedure.source = path;
  return procedure;
}

ProcedureDraft load_procedure_draft(const std::filesystem::path& path) {
  ProcedureDraft draft = parse_draft(read_procedure_file(path), path.string());
  draft.procedure.source = path;
  return draft;
}

}  // namespace rig::procedures
