#include "export_formats.h"

#include <cstdio>
#include <sstream>

namespace rig::cli {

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

}  // namespace

json export_json(const db::SessionRecord& session, const db::FitRecord& fit) {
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
  out["correction"] = {{"M", matrix_json(r.M)}, {"b", vector_json(r.b)}};
  if (r.model == solver::Model::kAffine) {
    out["model"] = {{"A", matrix_json(r.A)}, {"b", vector_json(r.b)}};
  }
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

std::string export_csv(const db::SessionRecord&, const db::FitRecord& fit) {
  const solver::FitResult& r = fit.result;
  std::ostringstream out;
  out << "name,value\n";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out << 'M' << i + 1 << j + 1 << ',' << exact(r.M(i, j)) << '\n';
  for (int i = 0; i < 3; ++i) out << 'b' << i + 1 << ',' << exact(r.b(i)) << '\n';
  if (r.model == solver::Model::kAffine) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out << 'A' << i + 1 << j + 1 << ',' << exact(r.A(i, j)) << '\n';
  }
  return out.str();
}

std::string export_c_header(const db::SessionRecord& session, const db::FitRecord& fit) {
  const solver::FitResult& r = fit.result;
  std::ostringstream out;
  out << "/* Magnetometer correction exported by rig: session " << session.id << ", fit "
      << fit.id << " (" << solver::to_string(r.model) << ", " << solver::to_string(r.loss)
      << "), " << fit.created << ".\n"
      << " * Sensor: " << session.sensor.value_or("unspecified") << ".\n"
      << " * Apply to a raw reading Fm in nT: F^ = M (Fm - b). Valid C89, C99 and C++. */\n"
      << "#ifndef RIG_CALIBRATION_H\n#define RIG_CALIBRATION_H\n\n"
      << "/* C89 has no inline; C99 and C++ do. */\n"
      << "#if defined(__cplusplus) || (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L)\n"
      << "#define RIG_CALIBRATION_INLINE static inline\n#else\n"
      << "#define RIG_CALIBRATION_INLINE static\n#endif\n\n"
      << "static const double rig_calibration_M[3][3] = {\n";
  for (int i = 0; i < 3; ++i) {
    out << "    {" << exact(r.M(i, 0)) << ", " << exact(r.M(i, 1)) << ", " << exact(r.M(i, 2))
        << "}" << (i < 2 ? "," : "") << "\n";
  }
  out << "};\n\n/* nT */\nstatic const double rig_calibration_b[3] = {" << exact(r.b(0)) << ", "
      << exact(r.b(1)) << ", " << exact(r.b(2)) << "};\n\n"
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

}  // namespace rig::cli
