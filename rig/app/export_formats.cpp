#include "rig/app/export_formats.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "export_common.h"
#include "rig/app/autopilot_export.h"
#include "rig/app/text_escape.h"

namespace rig::app {

namespace {

using nlohmann::json;
using solver::Mat3;
using solver::Vec3;

using internal::Correction;
using internal::deployed_correction;
using internal::exact;
using internal::require_correction;

json matrix_json(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

json vector_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

json stats_json(const solver::ErrorStats& e) {
  return {{"min", e.min}, {"max", e.max}, {"mean", e.mean}, {"rms", e.rms}, {"max_abs", e.max_abs}};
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

}  // namespace

json export_json(const Report& report) {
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
                {"created", fit.created}};
  add_model_parts(fit, out);
  out["covariance"] = covariance_json(r);
  json stats = {{"fit", set_json(r.fit_set)}};
  if (r.test_set) stats["test"] = set_json(*r.test_set);
  if (r.cross_validation) stats["cv"] = set_json(*r.cross_validation);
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
  if (!nT) return out.str();
  if (has_model_matrix(r)) csv_matrix(out, "A", r.A);
  if (r.decomposition && r.decomposition->orthogonality_given) {
    csv_matrix(out, "C", r.decomposition->C);
    csv_matrix(out, "K", r.decomposition->K);
    csv_vector(out, "Fc", r.decomposition->Fc);
  }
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

std::string c_header_upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

// measured_nT, measured_LSB, ...: the unit in the argument's name.
std::string c_header_unit_suffix(const OutputUnits& units) {
  return std::string(to_string(units.unit));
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
  const std::string P = c_header_upper(p);
  const solver::FitResult& r = fit.result;
  const Correction deployed = deployed_correction(r);
  const Mat3& M = deployed.M;
  const Vec3 b = deployed.b / units.nT_per_unit();
  std::ostringstream out;
  out << "/* Magnetometer correction exported by rig: session " << session.id << ", fit " << fit.id
      << " (" << solver::to_string(r.model) << ", " << solver::to_string(r.loss)
      << (r.composition ? ", composed with the sensor's own calibration" : "") << "), "
      << fit.created << ".\n"
      << " * Sensor: " << c_comment_text(session.sensor.value_or("unspecified")) << ".\n"
      << " * Apply to a raw reading Fm in " << c_comment_text(units.label())
      << ": F^ = M (Fm - b), F^ in the same unit. Valid C89, C99 and C++. */\n"
      << "#ifndef " << P << "H\n#define " << P << "H\n\n"
      << "/* C89 has no inline; C99 and C++ do. */\n"
      << "#if defined(__cplusplus) || (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L)\n"
      << "#define " << P << "INLINE static inline\n#else\n"
      << "#define " << P << "INLINE static\n#endif\n\n"
      << "static const " << t << " " << p << "M[3][3] = {\n";
  for (int i = 0; i < 3; ++i) {
    out << "    {" << c_header_literal(M(i, 0), type) << ", " << c_header_literal(M(i, 1), type)
        << ", " << c_header_literal(M(i, 2), type) << "}" << (i < 2 ? "," : "") << "\n";
  }
  out << "};\n\n/* " << c_comment_text(units.label()) << " */\nstatic const " << t << " " << p
      << "b[3] = {" << c_header_literal(b(0), type) << ", " << c_header_literal(b(1), type) << ", "
      << c_header_literal(b(2), type) << "};\n\n"
      << P << "INLINE void " << p << "apply(const " << t << " measured_" << u << "[3], " << t
      << " corrected_" << u << "[3]) {\n"
      << "  int i;\n"
      << "  " << t << " d[3];\n"
      << "  for (i = 0; i < 3; ++i) d[i] = measured_" << u << "[i] - " << p << "b[i];\n"
      << "  for (i = 0; i < 3; ++i)\n"
      << "    corrected_" << u << "[i] = " << p << "M[i][0] * d[0] + " << p << "M[i][1] * d[1] + "
      << p << "M[i][2] * d[2];\n"
      << "}\n\n#endif /* " << P << "H */\n";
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
}

ExportText render_export(const Report& report, ExportFormat format, const ExportOptions& options) {
  check_export_options(format, options);
  switch (format) {
    case ExportFormat::kJson:
      return {export_json(report).dump(2) + "\n", {}};
    case ExportFormat::kCsv:
      return {export_csv(report, options.units.value_or(OutputUnits{})), {}};
    case ExportFormat::kCHeader:
      return {export_c_header(report, options), {}};
    case ExportFormat::kArdupilot:
      return export_ardupilot(report, options);
    case ExportFormat::kPx4:
      return export_px4(report, options);
  }
  throw std::logic_error("unknown export format");
}

std::string render_export(const Report& report, ExportFormat format) {
  return render_export(report, format, ExportOptions{}).text;
}

}  // namespace rig::app
