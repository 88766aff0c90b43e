// FitOptions and FitResult as JSON, lossless: every field is written; doubles go through
// nlohmann's shortest round-trip form, and non-finite ones (which JSON cannot hold and
// nlohmann would turn into null) as the strings "NaN", "Infinity", "-Infinity". Empty
// optionals are written as null (but for the covariance, left out when absent); on reading, a
// null or absent key is an empty optional, so that fits stored before a field existed still
// read.
#include "rig/db/fit_json.h"

#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rig/db/database.h"

namespace rig::db {
namespace {

using nlohmann::json;
using solver::Mat3;
using solver::Vec3;

// ---- writing ----

json number(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return value;
}

template <typename T, typename F>
json optional(const std::optional<T>& value, F&& convert) {
  return value ? convert(*value) : json(nullptr);
}

json vec_json(const Vec3& v) { return json::array({number(v(0)), number(v(1)), number(v(2))}); }

// Row-major: [[a11, a12, a13], [a21, ...], ...].
json mat_json(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) {
    rows.push_back(json::array({number(m(r, 0)), number(m(r, 1)), number(m(r, 2))}));
  }
  return rows;
}

// Row-major rows of a square matrix (the parameters' covariance).
json square_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(number(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}

json stats_json(const solver::ErrorStats& s) {
  return {{"n", s.n},
          {"min", number(s.min)},
          {"max", number(s.max)},
          {"mean", number(s.mean)},
          {"rms", number(s.rms)},
          {"max_abs", number(s.max_abs)}};
}

json set_json(const solver::SetSummary& s) {
  return {{"before", stats_json(s.before)}, {"after", stats_json(s.after)}};
}

json decomposition_json(const solver::Decomposition& d) {
  return {{"C", mat_json(d.C)},
          {"K", mat_json(d.K)},
          {"Fc", vec_json(d.Fc)},
          {"orthogonality_given", d.orthogonality_given}};
}

}  // namespace

json to_json(const solver::ReadingResult& r) {
  return {{"label", r.label},
          {"set", std::string(to_string(r.set))},
          {"before_nT", number(r.before_nT)},
          {"after_nT", number(r.after_nT)},
          {"cv_after_nT", optional(r.cv_after_nT, number)},
          {"vector_residual_nT", optional(r.vector_residual_nT, vec_json)},
          {"outlier", r.outlier}};
}

namespace {

json numbers_json(const std::vector<double>& values) {
  json out = json::array();
  for (const double v : values) out.push_back(number(v));
  return out;
}

json lab_field_json(const solver::LabField& f) {
  return {{"field_nT", vec_json(f.field_nT)},
          {"std_error_nT", vec_json(f.std_error_nT)},
          {"source", f.source}};
}

json lab_field_estimate_json(const solver::LabFieldEstimate& e) {
  return {{"lab_field", lab_field_json(e.lab_field)},
          {"n", e.n},
          {"residual_nT", numbers_json(e.residual_nT)},
          {"rms_residual_nT", number(e.rms_residual_nT)},
          {"max_residual_nT", number(e.max_residual_nT)},
          {"rms_angle_deg", number(e.rms_angle_deg)}};
}

json attitude_json(const solver::AttitudeModel& a) {
  return {{"lab_field", lab_field_json(a.lab_field)},
          {"frame",
           {{"rotation", mat_json(a.frame.rotation)},
            {"angle_deg", number(a.frame.angle_deg)},
            {"axis", vec_json(a.frame.axis)}}},
          {"chain", a.chain}};
}

json sinusoid_json(const solver::SinusoidFit& f) {
  return {{"offset_nT", number(f.offset_nT)},
          {"amplitude_nT", number(f.amplitude_nT)},
          {"phase_deg", number(f.phase_deg)},
          {"amplitude_std_error_nT", number(f.amplitude_std_error_nT)},
          {"phase_std_error_deg", number(f.phase_std_error_deg)},
          {"rms_residual_nT", number(f.rms_residual_nT)},
          {"n", f.n}};
}

json hysteresis_json(const solver::Hysteresis& h) {
  return {{"pairs", h.pairs},
          {"max_abs_nT", vec_json(h.max_abs_nT)},
          {"rms_nT", vec_json(h.rms_nT)},
          {"max_abs_all_nT", number(h.max_abs_all_nT)},
          {"rms_all_nT", number(h.rms_all_nT)}};
}

json scan_json(const solver::ScanFit& s) {
  json channels = json::array();
  for (const auto& c : s.channels) channels.push_back(sinusoid_json(c));
  return {{"rotation_axis", std::string(1, s.rotation_axis)},
          {"channels", channels},
          {"distinct_angles", s.distinct_angles},
          {"largest_gap_deg", number(s.largest_gap_deg)},
          {"hysteresis", hysteresis_json(s.hysteresis)}};
}

json orthogonality_json(const solver::OrthogonalityResult& o) {
  json scans = json::array();
  for (const auto& s : o.scans) scans.push_back(scan_json(s));
  return {{"C", mat_json(o.C)},
          {"angles_deg", vec_json(o.angles_deg)},
          {"angle_std_error_deg", vec_json(o.angle_std_error_deg)},
          {"axis_angles_deg", vec_json(o.axis_angles_deg)},
          {"scans", scans},
          {"warnings", o.warnings}};
}

json composition_json(const solver::Composition& c) {
  json stages = json::array();
  for (const auto& s : c.stages) {
    stages.push_back({{"name", s.name}, {"fit", stats_json(s.fit)}, {"test", stats_json(s.test)}});
  }
  return {{"sensor_model", std::string(to_string(c.sensor_model))},
          {"sensor_source", c.sensor_source},
          {"sensor_M", mat_json(c.sensor_M)},
          {"sensor_b", vec_json(c.sensor_b)},
          {"M", mat_json(c.M)},
          {"b", vec_json(c.b)},
          {"stages", stages}};
}

json cross_validation_json(const solver::ThermalCrossValidation& cv) {
  json points = json::array();
  for (const auto& p : cv.points)
    points.push_back({{"point_C", number(p.point_c)}, {"after_rms_nT", number(p.after_rms_nT)}});
  return {{"order", std::string(solver::to_string(cv.order))},
          {"points", points},
          {"rms_nT", number(cv.rms_nT)},
          {"after_nT", numbers_json(cv.after_nT)}};
}

json drift_json(const solver::DriftRecord& d) {
  json figures = json::object();
  for (const auto& [name, value] : d.figures) figures[name] = number(value);
  return {{"correction", d.correction},
          {"reference_logged", d.reference_logged},
          {"moved_nT", number(d.moved_nT)},
          {"reference_noise_nT", optional(d.reference_noise_nT, number)},
          {"correction_sigma_nT", optional(d.correction_sigma_nT, number)},
          {"without_reference", d.without_reference},
          {"scalar_only", d.scalar_only},
          {"figures", figures},
          {"uncorrected_fit_set", optional(d.uncorrected_fit_set, set_json)},
          {"uncorrected_test_set", optional(d.uncorrected_test_set, set_json)}};
}

json thermal_json(const solver::ThermalResult& t) {
  const solver::ThermalFit& f = t.fit;
  json out = {{"order", std::string(solver::to_string(f.order))},
              {"T0_C", number(f.t0_c)},
              {"a", mat_json(f.a)},
              {"b0", vec_json(f.b0)},
              {"b1", vec_json(f.b1)},
              {"b2", vec_json(f.b2)},
              {"s1", vec_json(f.s1)},
              {"a_se", mat_json(f.a_se)},
              {"b0_se", vec_json(f.b0_se)},
              {"b1_se", vec_json(f.b1_se)},
              {"b2_se", vec_json(f.b2_se)},
              {"s1_se", vec_json(f.s1_se)},
              {"rms_nT", number(f.rms_nT)},
              {"iterations", f.iterations},
              {"condition_number", number(f.condition_number)},
              {"points_C", numbers_json(t.points_c)},
              {"min_C", number(t.min_c)},
              {"max_C", number(t.max_c)},
              {"choice",
               {{"order", std::string(solver::to_string(t.choice.order))},
                {"reason", t.choice.reason},
                {"linear", optional(t.choice.linear, cross_validation_json)},
                {"quadratic", optional(t.choice.quadratic, cross_validation_json)}}}};
  if (f.form == solver::ThermalForm::kTotal) out["form"] = "total";  // the scalar model's
  return out;
}

json summary_json(const solver::SolverSummary& s) {
  return {{"algorithm", s.algorithm},           {"termination", s.termination},
          {"iterations", s.iterations},         {"initial_cost", number(s.initial_cost)},
          {"final_cost", number(s.final_cost)}, {"seconds", number(s.seconds)},
          {"end_state", s.end_state},           {"converged", s.converged}};
}

// ---- reading ----
// nlohmann's exceptions (missing key, wrong type) are turned into db::Error by the public
// functions below; these helpers add the checks nlohmann cannot know about.

[[noreturn]] void fail(const std::string& what) {
  throw Error("invalid stored fit JSON: " + what, SQLITE_MISMATCH);
}

double get_number(const json& j) {
  if (j.is_string()) {
    const auto& text = j.get_ref<const std::string&>();
    if (text == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (text == "Infinity") return std::numeric_limits<double>::infinity();
    if (text == "-Infinity") return -std::numeric_limits<double>::infinity();
    fail("'" + text + "' is not a number");
  }
  if (!j.is_number()) fail("expected a number, found " + j.dump());
  return j.get<double>();
}

double number_at(const json& j, const char* key) { return get_number(j.at(key)); }

// An optional is null or absent when empty.
bool present(const json& j, const char* key) { return j.contains(key) && !j.at(key).is_null(); }

Vec3 get_vec(const json& j) {
  if (!j.is_array() || j.size() != 3) fail("expected a 3-vector, found " + j.dump());
  return Vec3(get_number(j[0]), get_number(j[1]), get_number(j[2]));
}

Mat3 get_mat(const json& j) {
  if (!j.is_array() || j.size() != 3) fail("expected a 3x3 matrix, found " + j.dump());
  Mat3 m;
  for (int r = 0; r < 3; ++r) m.row(r) = get_vec(j[static_cast<size_t>(r)]).transpose();
  return m;
}

solver::Model get_model(const json& j) {
  const auto model = solver::model_from_string(j.get<std::string>());
  if (!model) fail("unknown model " + j.dump());
  return *model;
}

solver::Loss get_loss(const json& j) {
  const auto loss = solver::loss_from_string(j.get<std::string>());
  if (!loss) fail("unknown loss " + j.dump());
  return *loss;
}

solver::ReadingSet get_set(const json& j) {
  const auto set = solver::reading_set_from_string(j.get<std::string>());
  if (!set) fail("unknown reading set " + j.dump());
  return *set;
}

solver::ErrorStats get_stats(const json& j) {
  solver::ErrorStats s;
  s.n = j.at("n").get<int>();
  s.min = number_at(j, "min");
  s.max = number_at(j, "max");
  s.mean = number_at(j, "mean");
  s.rms = number_at(j, "rms");
  s.max_abs = number_at(j, "max_abs");
  return s;
}

solver::SetSummary get_set_summary(const json& j) {
  return {get_stats(j.at("before")), get_stats(j.at("after"))};
}

solver::Decomposition get_decomposition(const json& j) {
  solver::Decomposition d;
  d.C = get_mat(j.at("C"));
  d.K = get_mat(j.at("K"));
  d.Fc = get_vec(j.at("Fc"));
  d.orthogonality_given = j.at("orthogonality_given").get<bool>();
  return d;
}

solver::ReadingResult get_reading(const json& j) {
  solver::ReadingResult r;
  r.label = j.at("label").get<std::string>();
  r.set = get_set(j.at("set"));
  r.before_nT = number_at(j, "before_nT");
  r.after_nT = number_at(j, "after_nT");
  if (present(j, "cv_after_nT")) r.cv_after_nT = number_at(j, "cv_after_nT");
  if (present(j, "vector_residual_nT")) r.vector_residual_nT = get_vec(j.at("vector_residual_nT"));
  r.outlier = j.at("outlier").get<bool>();
  return r;
}

// Keys added after fits were first stored (attitude model, plane scans, composition): absent
// in older stored fits, where they read as their defaults.
std::string string_or_empty(const json& j, const char* key) {
  return present(j, key) ? j.at(key).get<std::string>() : std::string();
}

std::vector<double> get_numbers(const json& j) {
  if (!j.is_array()) fail("expected an array of numbers, found " + j.dump());
  std::vector<double> out;
  for (const auto& v : j) out.push_back(get_number(v));
  return out;
}

solver::LabField get_lab_field(const json& j) {
  return {get_vec(j.at("field_nT")), get_vec(j.at("std_error_nT")),
          j.at("source").get<std::string>()};
}

solver::LabFieldEstimate get_lab_field_estimate(const json& j) {
  solver::LabFieldEstimate e;
  e.lab_field = get_lab_field(j.at("lab_field"));
  e.n = j.at("n").get<int>();
  e.residual_nT = get_numbers(j.at("residual_nT"));
  e.rms_residual_nT = number_at(j, "rms_residual_nT");
  e.max_residual_nT = number_at(j, "max_residual_nT");
  e.rms_angle_deg = number_at(j, "rms_angle_deg");
  return e;
}

solver::AttitudeModel get_attitude(const json& j) {
  solver::AttitudeModel a;
  a.lab_field = get_lab_field(j.at("lab_field"));
  const json& frame = j.at("frame");
  a.frame.rotation = get_mat(frame.at("rotation"));
  a.frame.angle_deg = number_at(frame, "angle_deg");
  a.frame.axis = get_vec(frame.at("axis"));
  a.chain = j.at("chain").get<std::string>();
  return a;
}

solver::SinusoidFit get_sinusoid(const json& j) {
  solver::SinusoidFit f;
  f.offset_nT = number_at(j, "offset_nT");
  f.amplitude_nT = number_at(j, "amplitude_nT");
  f.phase_deg = number_at(j, "phase_deg");
  f.amplitude_std_error_nT = number_at(j, "amplitude_std_error_nT");
  f.phase_std_error_deg = number_at(j, "phase_std_error_deg");
  f.rms_residual_nT = number_at(j, "rms_residual_nT");
  f.n = j.at("n").get<int>();
  return f;
}

solver::Hysteresis get_hysteresis(const json& j) {
  solver::Hysteresis h;
  h.pairs = j.at("pairs").get<int>();
  h.max_abs_nT = get_vec(j.at("max_abs_nT"));
  h.rms_nT = get_vec(j.at("rms_nT"));
  h.max_abs_all_nT = number_at(j, "max_abs_all_nT");
  h.rms_all_nT = number_at(j, "rms_all_nT");
  return h;
}

solver::ScanFit get_scan(const json& j) {
  solver::ScanFit s;
  const auto axis = j.at("rotation_axis").get<std::string>();
  if (axis.size() != 1) fail("a scan's rotation_axis must be one character, found " + axis);
  s.rotation_axis = axis[0];
  const json& channels = j.at("channels");
  if (!channels.is_array() || channels.size() != 3) {
    fail("a scan must have 3 channels, found " + channels.dump());
  }
  for (std::size_t k = 0; k < 3; ++k) s.channels[k] = get_sinusoid(channels[k]);
  s.distinct_angles = j.at("distinct_angles").get<int>();
  s.largest_gap_deg = number_at(j, "largest_gap_deg");
  s.hysteresis = get_hysteresis(j.at("hysteresis"));
  return s;
}

solver::OrthogonalityResult get_orthogonality(const json& j) {
  solver::OrthogonalityResult o;
  o.C = get_mat(j.at("C"));
  o.angles_deg = get_vec(j.at("angles_deg"));
  o.angle_std_error_deg = get_vec(j.at("angle_std_error_deg"));
  o.axis_angles_deg = get_vec(j.at("axis_angles_deg"));
  for (const auto& scan : j.at("scans")) o.scans.push_back(get_scan(scan));
  o.warnings = j.at("warnings").get<std::vector<std::string>>();
  return o;
}

solver::Composition get_composition(const json& j) {
  solver::Composition c;
  c.sensor_model = get_model(j.at("sensor_model"));
  c.sensor_source = j.at("sensor_source").get<std::string>();
  c.sensor_M = get_mat(j.at("sensor_M"));
  c.sensor_b = get_vec(j.at("sensor_b"));
  c.M = get_mat(j.at("M"));
  c.b = get_vec(j.at("b"));
  for (const auto& s : j.at("stages")) {
    c.stages.push_back(
        {s.at("name").get<std::string>(), get_stats(s.at("fit")), get_stats(s.at("test"))});
  }
  return c;
}

solver::SolverSummary get_summary(const json& j) {
  solver::SolverSummary s;
  s.algorithm = j.at("algorithm").get<std::string>();
  s.termination = j.at("termination").get<std::string>();
  s.iterations = j.at("iterations").get<int>();
  s.initial_cost = number_at(j, "initial_cost");
  s.final_cost = number_at(j, "final_cost");
  s.seconds = number_at(j, "seconds");
  // Fits stored before the solver told its end in words have neither: the raw code says it.
  s.end_state = j.value("end_state", "NLopt ended with " + s.termination);
  s.converged = j.value("converged", false);
  return s;
}

// A covariance matrix must be square with one row per parameter.
Eigen::MatrixXd get_square(const json& j, std::size_t size) {
  if (!j.is_array() || j.size() != size)
    fail("covariance: expected " + std::to_string(size) + " rows");
  const auto n = static_cast<Eigen::Index>(size);
  Eigen::MatrixXd m(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const json& row = j.at(static_cast<std::size_t>(r));
    if (!row.is_array() || row.size() != size)
      fail("covariance: row " + std::to_string(r + 1) + " must have " + std::to_string(size) +
           " entries");
    for (Eigen::Index c = 0; c < n; ++c) m(r, c) = get_number(row.at(static_cast<std::size_t>(c)));
  }
  return m;
}

solver::ThermalOrder get_thermal_order(const json& j) {
  const auto order = solver::thermal_order_from_string(j.get<std::string>());
  if (!order) fail("unknown thermal order " + j.dump());
  return *order;
}

solver::ThermalCrossValidation get_cross_validation(const json& j) {
  solver::ThermalCrossValidation cv;
  cv.order = get_thermal_order(j.at("order"));
  for (const auto& p : j.at("points"))
    cv.points.push_back({number_at(p, "point_C"), number_at(p, "after_rms_nT")});
  cv.rms_nT = number_at(j, "rms_nT");
  cv.after_nT = get_numbers(j.at("after_nT"));
  return cv;
}

solver::DriftRecord get_drift(const json& j) {
  solver::DriftRecord d;
  d.correction = j.at("correction").get<std::string>();
  d.reference_logged = j.at("reference_logged").get<bool>();
  d.moved_nT = number_at(j, "moved_nT");
  if (present(j, "reference_noise_nT")) d.reference_noise_nT = number_at(j, "reference_noise_nT");
  if (present(j, "correction_sigma_nT"))
    d.correction_sigma_nT = number_at(j, "correction_sigma_nT");
  d.without_reference = j.at("without_reference").get<int>();
  d.scalar_only = j.at("scalar_only").get<int>();
  for (const auto& [name, value] : j.at("figures").items()) d.figures[name] = get_number(value);
  if (present(j, "uncorrected_fit_set"))
    d.uncorrected_fit_set = get_set_summary(j.at("uncorrected_fit_set"));
  if (present(j, "uncorrected_test_set"))
    d.uncorrected_test_set = get_set_summary(j.at("uncorrected_test_set"));
  return d;
}

solver::ThermalResult get_thermal(const json& j) {
  solver::ThermalResult t;
  solver::ThermalFit& f = t.fit;
  f.order = get_thermal_order(j.at("order"));
  if (present(j, "form")) {
    if (j.at("form") != "total") fail("unknown thermal form " + j.at("form").dump());
    f.form = solver::ThermalForm::kTotal;
  }
  f.t0_c = number_at(j, "T0_C");
  f.a = get_mat(j.at("a"));
  f.b0 = get_vec(j.at("b0"));
  f.b1 = get_vec(j.at("b1"));
  f.b2 = get_vec(j.at("b2"));
  f.s1 = get_vec(j.at("s1"));
  f.a_se = get_mat(j.at("a_se"));
  f.b0_se = get_vec(j.at("b0_se"));
  f.b1_se = get_vec(j.at("b1_se"));
  f.b2_se = get_vec(j.at("b2_se"));
  f.s1_se = get_vec(j.at("s1_se"));
  f.rms_nT = number_at(j, "rms_nT");
  f.iterations = j.at("iterations").get<int>();
  f.condition_number = number_at(j, "condition_number");
  t.points_c = get_numbers(j.at("points_C"));
  t.min_c = number_at(j, "min_C");
  t.max_c = number_at(j, "max_C");
  const json& c = j.at("choice");
  t.choice.order = get_thermal_order(c.at("order"));
  t.choice.reason = c.at("reason").get<std::string>();
  if (present(c, "linear")) t.choice.linear = get_cross_validation(c.at("linear"));
  if (present(c, "quadratic")) t.choice.quadratic = get_cross_validation(c.at("quadratic"));
  return t;
}

solver::FitResult get_result(const json& j) {
  if (!j.is_object()) fail("a fit result must be an object, found " + j.dump());
  solver::FitResult r;
  r.model = get_model(j.at("model"));
  r.loss = get_loss(j.at("loss"));
  r.loss_scale_nT = number_at(j, "loss_scale_nT");
  r.loss_scale_auto = j.value("loss_scale_auto", false);  // fits before the automatic scale
  r.A = get_mat(j.at("A"));
  r.M = get_mat(j.at("M"));
  r.b = get_vec(j.at("b"));
  if (present(j, "decomposition")) r.decomposition = get_decomposition(j.at("decomposition"));
  for (const auto& p : j.at("parameters")) {
    r.parameters.push_back(
        {p.at("name").get<std::string>(), number_at(p, "value"), number_at(p, "std_error")});
  }
  // Absent in fits stored before the covariance was kept: an empty optional.
  if (present(j, "covariance")) r.covariance = get_square(j.at("covariance"), r.parameters.size());
  r.condition_number = number_at(j, "condition_number");
  if (present(j, "sphere_coverage")) r.sphere_coverage = number_at(j, "sphere_coverage");
  // Absent in a fit stored without them (schema v5): the store makes them again.
  if (j.contains("readings"))
    for (const auto& reading : j.at("readings")) r.readings.push_back(get_reading(reading));
  r.fit_set = get_set_summary(j.at("fit_set"));
  if (present(j, "test_set")) r.test_set = get_set_summary(j.at("test_set"));
  if (present(j, "cross_validation"))
    r.cross_validation = get_set_summary(j.at("cross_validation"));
  r.cross_validation_method = j.at("cross_validation_method").get<std::string>();
  r.outliers = j.at("outliers").get<std::vector<std::string>>();
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  r.summary = get_summary(j.at("summary"));
  if (present(j, "attitude")) r.attitude = get_attitude(j.at("attitude"));
  if (present(j, "orthogonality")) r.orthogonality = get_orthogonality(j.at("orthogonality"));
  if (present(j, "composition")) r.composition = get_composition(j.at("composition"));
  if (present(j, "lab_field_estimate")) {
    r.lab_field_estimate = get_lab_field_estimate(j.at("lab_field_estimate"));
  }
  if (present(j, "thermal")) r.thermal = get_thermal(j.at("thermal"));  // issue 31
  if (present(j, "drift")) r.drift = get_drift(j.at("drift"));          // issue 28
  return r;
}

solver::FitOptions get_options(const json& j) {
  if (!j.is_object()) fail("fit options must be an object, found " + j.dump());
  solver::FitOptions o;
  o.model = get_model(j.at("model"));
  o.loss = get_loss(j.at("loss"));
  o.loss_scale_nT = number_at(j, "loss_scale_nT");
  o.outlier_threshold = number_at(j, "outlier_threshold");
  if (present(j, "orthogonality")) o.orthogonality = get_mat(j.at("orthogonality"));
  o.orthogonality_source = string_or_empty(j, "orthogonality_source");
  if (present(j, "lab_field")) o.lab_field = get_lab_field(j.at("lab_field"));
  o.cross_validate = j.at("cross_validate").get<bool>();
  o.leave_one_out_max = j.at("leave_one_out_max").get<int>();
  o.k_folds = j.at("k_folds").get<int>();
  o.condition_warning = number_at(j, "condition_warning");
  o.max_iterations = j.at("max_iterations").get<int>();
  if (present(j, "thermal")) o.thermal = get_thermal_order(j.at("thermal"));
  return o;
}

}  // namespace

json to_json(const solver::FitOptions& options) {
  json out = {{"model", std::string(to_string(options.model))},
              {"loss", std::string(to_string(options.loss))},
              {"loss_scale_nT", number(options.loss_scale_nT)},
              {"outlier_threshold", number(options.outlier_threshold)},
              {"orthogonality", optional(options.orthogonality, mat_json)},
              {"orthogonality_source", options.orthogonality_source},
              {"lab_field", optional(options.lab_field, lab_field_json)},
              {"cross_validate", options.cross_validate},
              {"leave_one_out_max", options.leave_one_out_max},
              {"k_folds", options.k_folds},
              {"condition_warning", number(options.condition_warning)},
              {"max_iterations", options.max_iterations}};
  // Only when asked for: a fit at one temperature writes as it did before issue 31.
  if (options.thermal) out["thermal"] = std::string(solver::to_string(*options.thermal));
  return out;
}

json to_json(const solver::FitResult& result, bool with_readings) {
  json parameters = json::array();
  for (const auto& p : result.parameters) {
    parameters.push_back(
        {{"name", p.name}, {"value", number(p.value)}, {"std_error", number(p.std_error)}});
  }
  json readings = json::array();
  if (with_readings)
    for (const auto& r : result.readings) readings.push_back(to_json(r));
  json out = {{"model", std::string(to_string(result.model))},
              {"loss", std::string(to_string(result.loss))},
              {"loss_scale_nT", number(result.loss_scale_nT)},
              {"loss_scale_auto", result.loss_scale_auto},
              {"A", mat_json(result.A)},
              {"M", mat_json(result.M)},
              {"b", vec_json(result.b)},
              {"decomposition", optional(result.decomposition, decomposition_json)},
              {"parameters", parameters},
              {"condition_number", number(result.condition_number)},
              {"sphere_coverage", optional(result.sphere_coverage, number)},
              {"readings", readings},
              {"fit_set", set_json(result.fit_set)},
              {"test_set", optional(result.test_set, set_json)},
              {"cross_validation", optional(result.cross_validation, set_json)},
              {"cross_validation_method", result.cross_validation_method},
              {"outliers", result.outliers},
              {"warnings", result.warnings},
              {"summary", summary_json(result.summary)},
              {"attitude", optional(result.attitude, attitude_json)},
              {"orthogonality", optional(result.orthogonality, orthogonality_json)},
              {"composition", optional(result.composition, composition_json)},
              {"lab_field_estimate", optional(result.lab_field_estimate, lab_field_estimate_json)}};
  if (!with_readings) out.erase("readings");
  // Only when there is one: a fit stored before the covariance was kept writes as it did.
  if (result.covariance) out["covariance"] = square_json(*result.covariance);
  if (result.thermal) out["thermal"] = thermal_json(*result.thermal);
  // Only when recorded: a fit stored before issue 28's record writes as it did.
  if (result.drift) out["drift"] = drift_json(*result.drift);
  return out;
}

solver::FitOptions fit_options_from_json(const json& json_value) {
  try {
    return get_options(json_value);
  } catch (const json::exception& e) {
    fail(std::string("fit options: ") + e.what());
  }
}

solver::FitResult fit_result_from_json(const json& json_value) {
  try {
    return get_result(json_value);
  } catch (const json::exception& e) {
    fail(std::string("fit result: ") + e.what());
  }
}

}  // namespace rig::db
