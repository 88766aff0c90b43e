#include "rig/app/export_formats.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "text_escape.h"

namespace rig::app {

namespace {

using nlohmann::json;
using solver::Mat3;
using solver::Vec3;

// Round-trip precision: a deployed sensor must apply exactly the fitted numbers.
std::string exact(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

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

// The correction a deployed sensor applies: the composed one when the fit has it.
struct Correction {
  const Mat3& M;
  const Vec3& b;
};
Correction deployed_correction(const solver::FitResult& r) {
  if (r.composition) return {r.composition->M, r.composition->b};
  return {r.M, r.b};
}

bool has_model_matrix(const solver::FitResult& r) {
  return r.model == solver::Model::kAffine || r.model == solver::Model::kAttitude;
}

void require_correction(const db::FitRecord& fit, const char* format) {
  if (fit.result.model == solver::Model::kOrthogonality)
    throw std::invalid_argument("fit " + std::to_string(fit.id) +
                                " is an orthogonality fit: it has C but no correction to export as " +
                                format + "; use --format json");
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

std::string export_csv(const Report& report) {
  const db::FitRecord& fit = report.fit;
  require_correction(fit, "csv");
  const solver::FitResult& r = fit.result;
  const Correction deployed = deployed_correction(r);
  std::ostringstream out;
  out << "name,value\n";
  csv_matrix(out, "M", deployed.M);
  csv_vector(out, "b", deployed.b);
  if (has_model_matrix(r)) csv_matrix(out, "A", r.A);
  if (r.decomposition && r.decomposition->orthogonality_given) {
    csv_matrix(out, "C", r.decomposition->C);
    csv_matrix(out, "K", r.decomposition->K);
    csv_vector(out, "Fc", r.decomposition->Fc);
  }
  return out.str();
}

std::string export_c_header(const Report& report) {
  const db::SessionRecord& session = report.session;
  const db::FitRecord& fit = report.fit;
  require_correction(fit, "c-header");
  const solver::FitResult& r = fit.result;
  const Correction deployed = deployed_correction(r);
  const Mat3& M = deployed.M;
  const Vec3& b = deployed.b;
  std::ostringstream out;
  out << "/* Magnetometer correction exported by rig: session " << session.id << ", fit "
      << fit.id << " (" << solver::to_string(r.model) << ", " << solver::to_string(r.loss)
      << (r.composition ? ", composed with the sensor's own calibration" : "") << "), "
      << fit.created << ".\n"
      << " * Sensor: " << c_comment_text(session.sensor.value_or("unspecified")) << ".\n"
      << " * Apply to a raw reading Fm in nT: F^ = M (Fm - b). Valid C89, C99 and C++. */\n"
      << "#ifndef RIG_CALIBRATION_H\n#define RIG_CALIBRATION_H\n\n"
      << "/* C89 has no inline; C99 and C++ do. */\n"
      << "#if defined(__cplusplus) || (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L)\n"
      << "#define RIG_CALIBRATION_INLINE static inline\n#else\n"
      << "#define RIG_CALIBRATION_INLINE static\n#endif\n\n"
      << "static const double rig_calibration_M[3][3] = {\n";
  for (int i = 0; i < 3; ++i) {
    out << "    {" << exact(M(i, 0)) << ", " << exact(M(i, 1)) << ", " << exact(M(i, 2))
        << "}" << (i < 2 ? "," : "") << "\n";
  }
  out << "};\n\n/* nT */\nstatic const double rig_calibration_b[3] = {" << exact(b(0)) << ", "
      << exact(b(1)) << ", " << exact(b(2)) << "};\n\n"
      << "RIG_CALIBRATION_INLINE void rig_calibration_apply(const double measured_nT[3],\n"
      << "                                                  double corrected_nT[3]) {\n"
      << "  int i;\n"
      << "  double d[3];\n"
      << "  for (i = 0; i < 3; ++i) d[i] = measured_nT[i] - rig_calibration_b[i];\n"
      << "  for (i = 0; i < 3; ++i)\n"
      << "    corrected_nT[i] = rig_calibration_M[i][0] * d[0] + rig_calibration_M[i][1] * d[1] +\n"
      << "                      rig_calibration_M[i][2] * d[2];\n"
      << "}\n\n#endif /* RIG_CALIBRATION_H */\n";
  return out.str();
}

std::optional<ExportFormat> export_format_from_string(std::string_view name) {
  if (name == "json") return ExportFormat::kJson;
  if (name == "csv") return ExportFormat::kCsv;
  if (name == "c-header") return ExportFormat::kCHeader;
  return std::nullopt;
}

std::string_view to_string(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson: return "json";
    case ExportFormat::kCsv: return "csv";
    case ExportFormat::kCHeader: return "c-header";
  }
  return "?";
}

std::string render_export(const Report& report, ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson: return export_json(report).dump(2) + "\n";
    case ExportFormat::kCsv: return export_csv(report);
    case ExportFormat::kCHeader: return export_c_header(report);
  }
  throw std::logic_error("unknown export format");
}

}  // namespace rig::app
