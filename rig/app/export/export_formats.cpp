#include "rig/app/export/export_formats.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "export/export_common.h"
#include "export/thermal_export.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/export/autopilot_export.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/drift_report.h"

namespace rig::app {

namespace {

using nlohmann::json;
using solver::Mat3;
using solver::Vec3;

using internal::Correction;
using internal::deployed_correction;
using internal::exact;
using internal::require_correction;
using internal::standing_comment;

json matrix_json(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

json vector_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

json stats_json(const solver::ErrorStats& e) {
  return {{"min", e.min}, {"max", e.max}, {"mean", e.mean}, {"rms", e.rms}, {"max_abs", e.max_abs}};
}

// Which drift correction the fit applied (issue 28), as a reader of the file needs it: the name,
// the sentence the other formats carry, and what remains of the reference's noise.
json drift_json(const solver::FitResult& r) {
  const auto* d = r.drift ? &*r.drift : nullptr;
  return {{"correction", d ? json(d->correction) : json(nullptr)},
          {"statement", drift_statement(r)},
          {"correction_sigma_nT",
           d && d->correction_sigma_nT ? json(*d->correction_sigma_nT) : json(nullptr)}};
}

json set_json(const solver::SetSummary& s) {
  return {{"n", s.after.n}, {"before", stats_json(s.before)}, {"after", stats_json(s.after)}};
}

json optional_text(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

// The parameters' full covariance with their names; null for a fit stored without it.
json covariance_json(const solver::FitResult& r) {
  if (!r.covariance) return nullptr;
  json names = json::array();
  for (const auto& p : r.parameters) names.push_back(p.name);
  json rows = json::array();
  for (Eigen::Index i = 0; i < r.covariance->rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < r.covariance->cols(); ++j) row.push_back((*r.covariance)(i, j));
    rows.push_back(row);
  }
  return {{"parameters", names}, {"matrix", rows}};
}

bool has_model_matrix(const solver::FitResult& r) {
  return r.model == solver::Model::kAffine || r.model == solver::Model::kAttitude;
}

json model_json(const solver::FitResult& r, const solver::FitOptions& options) {
  json model = {{"A", matrix_json(r.A)}, {"b", vector_json(r.b)}};
  if (r.decomposition && r.decomposition->orthogonality_given) {
    model["C"] = matrix_json(r.decomposition->C);
    model["K"] = matrix_json(r.decomposition->K);
    model["Fc"] = vector_json(r.decomposition->Fc);
    model["C_source"] = options.orthogonality_source;
  }
  return model;
}

json composition_json(const solver::FitResult& r) {
  const auto& c = *r.composition;
  json stages = json::array();
  for (const auto& s : c.stages) {
    stages.push_back({{"name", s.name},
                      {"fit", {{"n", s.fit.n}, {"error", stats_json(s.fit)}}},
                      {"test", {{"n", s.test.n}, {"error", stats_json(s.test)}}}});
  }
  return {{"sensor_model", solver::to_string(c.sensor_model)},
          {"sensor_source", c.sensor_source},
          {"sensor_correction", {{"M", matrix_json(c.sensor_M)}, {"b", vector_json(c.sensor_b)}}},
          {"carrier_correction", {{"M", matrix_json(r.M)}, {"b", vector_json(r.b)}}},
          {"stages", stages}};
}

json lab_field_json(const solver::LabField& f) {
  return {{"field", vector_json(f.field_nT)},
          {"std_error", vector_json(f.std_error_nT)},
          {"source", f.source}};
}

json orthogonality_json(const solver::OrthogonalityResult& o) {
  return {{"C", matrix_json(o.C)},
          {"angles_deg", vector_json(o.angles_deg)},
          {"angle_std_error_deg", vector_json(o.angle_std_error_deg)},
          {"axis_angles_deg", vector_json(o.axis_angles_deg)}};
}

void add_model_parts(const db::FitRecord& fit, json& out) {
  const solver::FitResult& r = fit.result;
  if (r.model == solver::Model::kOrthogonality) {
    if (r.orthogonality) out["orthogonality"] = orthogonality_json(*r.orthogonality);
    return;
  }
  const Correction deployed = deployed_correction(r);
  out["correction"] = {{"M", matrix_json(deployed.M)}, {"b", vector_json(deployed.b)}};
  if (has_model_matrix(r)) out["model"] = model_json(r, fit.options);
  if (r.composition) out["composition"] = composition_json(r);
  if (r.attitude) {
    out["attitude"] = {{"lab_field", lab_field_json(r.attitude->lab_field)},
                       {"chain", r.attitude->chain},
                       {"frame_angle_deg", r.attitude->frame.angle_deg},
                       {"frame_axis", vector_json(r.attitude->frame.axis)}};
  }
}

const solver::CompositionStage* stage_named(const solver::Composition& c, const char* name) {
  for (const auto& s : c.stages)
    if (s.name == name) return &s;
  return nullptr;
}

// stats of a composed fit: before = the raw stage, after = the composed stage, per set.
json composed_stats(const solver::Composition& c) {
  const auto* raw = stage_named(c, "raw");
  const auto* composed = stage_named(c, "composed");
  if (!raw || !composed) return nullptr;
  const auto set = [](const solver::ErrorStats& before, const solver::ErrorStats& after) {
    return json{{"n", after.n}, {"before", stats_json(before)}, {"after", stats_json(after)}};
  };
  json out = {{"fit", set(raw->fit, composed->fit)}};
  if (composed->test.n > 0) out["test"] = set(raw->test, composed->test);
  return out;
}

// Each reading as the composed correction gives it, against the lab field's |B|; the carrier
// stage's figures (against the reading's own reference) under the stage's name.
json composed_readings(const Report& report, const RawReadings& raw) {
  const Correction deployed = deployed_correction(report.fit.result);
  json readings = json::array();
  for (const auto& t : internal::reading_truths(report, raw)) {
    const solver::ReadingResult& x = *t.reading;
    readings.push_back({{"label", x.label},
                        {"set", solver::to_string(x.set)},
                        {"before", t.measured_nT->norm() - t.truth_nT},
                        {"after", (deployed.M * (*t.measured_nT - deployed.b)).norm() - t.truth_nT},
                        {"carrier_before", x.before_nT},
                        {"carrier_after", x.after_nT},
                        {"outlier", x.outlier}});
  }
  return readings;
}

}  // namespace

RawReadings raw_readings(const db::Store& store, const Report& report) {
  RawReadings raw;
  const std::vector<db::StepRecord> steps = store.steps(report.session.id);
  const bool paired = std::any_of(steps.begin(), steps.end(), [](const db::StepRecord& s) {
    return s.phase == db::kCarrierPhase;
  });
  raw.reserve(steps.size());
  for (const auto& step : steps) {
    if (!step.mean_nT || (paired && step.phase != db::kCarrierPhase)) continue;
    raw.emplace(step.label, *step.mean_nT);
  }
  return raw;
}

json export_json(const Report& report, const RawReadings& raw) {
  const db::SessionRecord& session = report.session;
  const db::FitRecord& fit = report.fit;
  const solver::FitResult& r = fit.result;
  json out;
  out["format"] = "rig-calibration";
  out["format_version"] = kExportFormatVersion;
  out["session"] = {{"id", session.id},
                    {"created", session.created},
                    {"source", session.source},
                    {"sensor", optional_text(session.sensor)},
                    {"source_file", optional_text(session.source_file)},
                    {"source_sha256", optional_text(session.source_sha256)}};
  out["fit"] = {{"id", fit.id},
                {"model", solver::to_string(r.model)},
                {"loss", solver::to_string(r.loss)},
                {"created", fit.created},
                {"status", to_string(fit_standing(fit))},
                {"accepted_by", optional_text(fit.accepted_by)},
                {"accepted_at", optional_text(fit.accepted_at)},
                {"gate_reasons", fit.reasons},
                {"drift", drift_json(r)}};
  add_model_parts(fit, out);
  if (r.thermal) out["thermal"] = internal::thermal_json(*r.thermal);
  out["covariance"] = covariance_json(r);
  json stats = {{"fit", set_json(r.fit_set)}};
  if (r.test_set) stats["test"] = set_json(*r.test_set);
  if (r.cross_validation) stats["cv"] = set_json(*r.cross_validation);
  if (r.composition) {
    // The composed correction's own figures; the carrier stage's are kept under its name.
    out["stats"] = composed_stats(*r.composition);
    out["carrier_stats"] = stats;
    out["readings"] = composed_readings(report, raw);
    return out;
  }
  out["stats"] = stats;
  json readings = json::array();
  for (const auto& x : r.readings) {
    readings.push_back({{"label", x.label},
                        {"set", solver::to_string(x.set)},
                        {"before", x.before_nT},
                        {"after", x.after_nT},
                        {"outlier", x.outlier}});
  }
  out["readings"] = readings;
  return out;
}

namespace {

void csv_matrix(std::ostream& out, const char* name, const Mat3& m) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out << name << i + 1 << j + 1 << ',' << exact(m(i, j)) << '\n';
}

void csv_vector(std::ostream& out, const char* name, const Vec3& v) {
  for (int i = 0; i < 3; ++i) out << name << i + 1 << ',' << exact(v(i)) << '\n';
}

}  // namespace

std::string export_csv(const Report& report, const OutputUnits& units) {
  const db::FitRecord& fit = report.fit;
  require_correction(fit, "csv");
  const solver::FitResult& r = fit.result;
  const Correction deployed = deployed_correction(r);
  const bool nT = units.unit == FieldUnit::kNanotesla;
  std::ostringstream out;
  out << "name,value\n";
  csv_matrix(out, "M", deployed.M);
  // In other units only the deployed correction is given: A, C, K and Fc stay the model's, in nT.
  csv_vector(out, "b", deployed.b / units.nT_per_unit());
  if (nT) {
    if (has_model_matrix(r)) csv_matrix(out, "A", r.A);
    if (r.decomposition && r.decomposition->orthogonality_given) {
      csv_matrix(out, "C", r.decomposition->C);
      csv_matrix(out, "K", r.decomposition->K);
      csv_vector(out, "Fc", r.decomposition->Fc);
    }
  }
  // Last, so that a reader of the numbers above finds them where it always did.
  for (const auto& [name, value] : internal::standing_rows(fit))
    out << name << ',' << internal::csv_field(value) << '\n';
  out << "drift_correction," << internal::csv_field(drift_statement(r)) << '\n';
  return out.str();
}

namespace {

// A C floating literal of the type: doubles exact; floats with 9 significant digits (what
// round-trips a float) and an f suffix, with a point so that "1" does not become "1f".
std::string c_header_literal(double value, CType type) {
  if (type == CType::kDouble) return exact(value);
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  std::string text = buffer;
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text + "f";
}

// measured_nT, measured_LSB, ...: the unit in the argument's name.
std::string c_header_unit_suffix(const OutputUnits& units) {
  return std::string(to_string(units.unit));
}

// The header's identifiers are the prefix followed by M, b, apply, INLINE and H; whether
// they are reserved depends on the prefix alone (C17 7.1.3 and 7.31, C++20 [lex.name]).
const char* reserved_by_the_standard(const std::string& p) {
  const auto upper_at = [&](std::size_t i) {
    return i < p.size() && std::isupper(static_cast<unsigned char>(p[i]));
  };
  const auto digit_at = [&](std::size_t i) {
    return i < p.size() && std::isdigit(static_cast<unsigned char>(p[i]));
  };
  if (p.front() == '_') return "names that begin with an underscore";
  if (p.find("__") != std::string::npos) return "names that contain a double underscore (C++)";
  if (p.front() == 'E' && (upper_at(1) || digit_at(1) || p.size() == 1))
    return "macros that begin with E and a digit or capital (errno.h)";
  if (p.rfind("LC_", 0) == 0 && (upper_at(3) || p.size() == 3))
    return "macros that begin with LC_ and a capital (locale.h)";
  if (p.rfind("SIG", 0) == 0 && (upper_at(3) || p.size() == 3 || p[3] == '_'))
    return "macros that begin with SIG and a capital or SIG_ (signal.h)";
  return nullptr;
}

}  // namespace

void check_symbol_prefix(const std::string& prefix) {
  const auto alpha = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto alnum = [&](char c) {
    return alpha(c) || std::isdigit(static_cast<unsigned char>(c));
  };
  if (prefix.empty() || !alpha(prefix.front()) || !std::all_of(prefix.begin(), prefix.end(), alnum))
    throw std::invalid_argument("--symbol-prefix: '" + prefix +
                                "' is not the start of a C identifier (letters, digits and _, "
                                "not starting with a digit)");
  if (const char* why = reserved_by_the_standard(prefix))
    throw std::invalid_argument("--symbol-prefix: '" + prefix +
                                "' would make identifiers that C and C++ reserve: " + why);
}

std::string export_c_header(const Report& report, const ExportOptions& options) {
  const db::SessionRecord& session = report.session;
  const db::FitRecord& fit = report.fit;
  require_correction(fit, "c-header");
  const std::string p = options.symbol_prefix.value_or(std::string(kDefaultSymbolPrefix));
  check_symbol_prefix(p);
  const CType type = options.c_type.value_or(CType::kDouble);
  const OutputUnits units = options.units.value_or(OutputUnits{});
  const std::string t = type == CType::kFloat ? "float" : "double";
  const std::string u = c_header_unit_suffix(units);
  const solver::FitResult& r = fit.result;
  const Correction deployed = deployed_correction(r);
  const Mat3& M = deployed.M;
  const Vec3 b = deployed.b / units.nT_per_unit();
  std::ostringstream out;
  out << "/* Magnetometer correction exported by rig: session " << session.id << ", fit " << fit.id
      << " (" << solver::to_string(r.model) << ", " << solver::to_string(r.loss)
      << (r.composition ? ", composed with the sensor's own calibration" : "") << "), "
      << fit.created << ".\n"
      << " * " << c_comment_text(standing_comment(fit)) << ".\n"
      << " * " << c_comment_text(drift_statement(r)) << ".\n"
      << " * Sensor: " << c_comment_text(session.sensor.value_or("unspecified")) << ".\n"
      << " * Apply to a raw reading Fm in " << c_comment_text(units.label())
      << (r.thermal ? " at the sensor's temperature T: F^ = M diag(1 / (1 + s_T dT)) (Fm - b(T))"
                    : ": F^ = M (Fm - b)")
      << ", F^ in the same unit. Valid C89, C99, C11, C17 and C++98 on. */\n"
      // The guard and the macro keep the prefix's case: prefixes that differ only in case
      // are two sensors' headers, and must not skip one another.
      << "#ifndef " << p << "H\n#define " << p << "H\n\n"
      << "/* C89 has no inline, and warns of a static function a unit does not call. */\n"
      << "#if defined(__cplusplus) || (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L)\n"
      << "#define " << p << "INLINE static inline\n"
      << "#elif defined(__GNUC__)\n"
      << "#define " << p << "INLINE static __attribute__((unused))\n#else\n"
      << "#define " << p << "INLINE static\n#endif\n\n"
      << "static const " << t << " " << p << "M[3][3] = {\n";
  for (int i = 0; i < 3; ++i) {
    out << "    {" << c_header_literal(M(i, 0), type) << ", " << c_header_literal(M(i, 1), type)
        << ", " << c_header_literal(M(i, 2), type) << "}" << (i < 2 ? "," : "") << "\n";
  }
  out << "};\n\n/* " << c_comment_text(units.label()) << " */\nstatic const " << t << " " << p
      << "b[3] = {" << c_header_literal(b(0), type) << ", " << c_header_literal(b(1), type) << ", "
      << c_header_literal(b(2), type) << "};\n\n";
  if (r.thermal) {  // apply(measured, temperature, corrected): export/thermal_export.h
    internal::write_thermal_c_apply(out, *r.thermal, p, t, u, units.nT_per_unit(),
                                    [type](double v) { return c_header_literal(v, type); });
    out << "\n#endif /* " << p << "H */\n";
    return out.str();
  }
  out << p << "INLINE void " << p << "apply(const " << t << " measured_" << u << "[3], " << t
      << " corrected_" << u << "[3]) {\n"
      << "  int i;\n"
      << "  " << t << " d[3];\n"
      << "  for (i = 0; i < 3; ++i) d[i] = measured_" << u << "[i] - " << p << "b[i];\n"
      << "  for (i = 0; i < 3; ++i)\n"
      << "    corrected_" << u << "[i] = " << p << "M[i][0] * d[0] + " << p << "M[i][1] * d[1] + "
      << p << "M[i][2] * d[2];\n"
      << "}\n\n#endif /* " << p << "H */\n";
  return out.str();
}

std::optional<ExportFormat> export_format_from_string(std::string_view name) {
  if (name == "json") return ExportFormat::kJson;
  if (name == "csv") return ExportFormat::kCsv;
  if (name == "c-header") return ExportFormat::kCHeader;
  if (name == "ardupilot") return ExportFormat::kArdupilot;
  if (name == "px4") return ExportFormat::kPx4;
  return std::nullopt;
}

std::string_view to_string(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson:
      return "json";
    case ExportFormat::kCsv:
      return "csv";
    case ExportFormat::kCHeader:
      return "c-header";
    case ExportFormat::kArdupilot:
      return "ardupilot";
    case ExportFormat::kPx4:
      return "px4";
  }
  return "?";
}

void check_export_options(ExportFormat format, const ExportOptions& options) {
  const std::string name(to_string(format));
  const auto refuse = [&](const char* option, const char* takes) {
    throw std::invalid_argument(std::string(option) + " does not apply to --format " + name +
                                " (only to " + takes + ")");
  };
  const bool autopilot = format == ExportFormat::kArdupilot || format == ExportFormat::kPx4;
  if (options.instance && !autopilot) refuse("--instance", "ardupilot and px4");
  if (options.units && format != ExportFormat::kCHeader && format != ExportFormat::kCsv)
    refuse("--units", autopilot ? "c-header and csv: the autopilot's units are fixed"
                                : "c-header and csv: json is always in nT");
  if (options.symbol_prefix && format != ExportFormat::kCHeader)
    refuse("--symbol-prefix", "c-header");
  if (options.c_type && format != ExportFormat::kCHeader) refuse("--type", "c-header");
  if (options.orientation && format != ExportFormat::kArdupilot)
    refuse("--orientation",
           autopilot ? "ardupilot: PX4 applies CAL_MAGn_ROT after the correction" : "ardupilot");
  if (options.vehicle_id && format != ExportFormat::kPx4) refuse("--vehicle-id", "px4");
}

ExportText render_export(const Report& report, ExportFormat format, const ExportOptions& options,
                         const RawReadings& raw) {
  check_export_options(format, options);
  ExportText out;
  switch (format) {
    case ExportFormat::kJson:
      out = {export_json(report, raw).dump(2) + "\n", {}};
      break;
    case ExportFormat::kCsv:
      out = {export_csv(report, options.units.value_or(OutputUnits{})), {}};
      break;
    case ExportFormat::kCHeader:
      out = {export_c_header(report, options), {}};
      break;
    case ExportFormat::kArdupilot:
      out = export_ardupilot(report, options);
      break;
    case ExportFormat::kPx4:
      out = export_px4(report, options, raw);
      break;
  }
  const auto& thermal = report.fit.result.thermal;
  if (thermal && format != ExportFormat::kCHeader && format != ExportFormat::kJson &&
      format != ExportFormat::kPx4)  // px4 carries the offsets' polynomial: autopilot_export.cpp
    out.warnings.push_back(internal::thermal_left_out(*thermal, to_string(format).data()));
  const FitStanding standing = fit_standing(report.fit);
  if (standing == FitStanding::kRejected || standing == FitStanding::kGatesOverridden)
    out.warnings.insert(out.warnings.begin(), "fit " + std::to_string(report.fit.id) + " is " +
                                                  standing_text(report.fit));
  return out;
}

std::string render_export(const Report& report, ExportFormat format, const RawReadings& raw) {
  return render_export(report, format, ExportOptions{}, raw).text;
}

}  // namespace rig::app
