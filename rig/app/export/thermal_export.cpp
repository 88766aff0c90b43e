#include "export/thermal_export.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rig::app::internal {
namespace {

nlohmann::json vec(const solver::Vec3& v) { return {v.x(), v.y(), v.z()}; }

void c_array(std::ostream& out, const std::string& name, const std::string& t,
             const solver::Vec3& v, const std::function<std::string(double)>& literal) {
  out << "static const " << t << " " << name << "[3] = {" << literal(v(0)) << ", " << literal(v(1))
      << ", " << literal(v(2)) << "};\n";
}

}  // namespace

void write_thermal_c_apply(std::ostream& out, const solver::ThermalResult& thermal,
                           const std::string& p, const std::string& t, const std::string& u,
                           double nT_per_unit, const std::function<std::string(double)>& literal) {
  const solver::ThermalFit& f = thermal.fit;
  out << "/* Across temperature (" << solver::to_string(f.order) << " offsets, linear scale), "
      << "fitted at " << thermal.points_c.size() << " points from " << thermal.min_c << " to "
      << thermal.max_c << " C; outside that range it extrapolates.\n"
      << " * b(T) = b + b_T dT + b_T2 dT^2, scale (1 + s_T dT), dT = T - T0, T in degrees C. */\n"
      << "static const " << t << " " << p << "T0_C = " << literal(f.t0_c) << ";\n";
  c_array(out, p + "b_T", t, f.b1 / nT_per_unit, literal);
  c_array(out, p + "b_T2", t, f.b2 / nT_per_unit, literal);
  c_array(out, p + "s_T", t, f.s1, literal);
  out << "\n"
      << p << "INLINE void " << p << "apply(const " << t << " measured_" << u << "[3], " << t
      << " temperature_C, " << t << " corrected_" << u << "[3]) {\n"
      << "  int i;\n"
      << "  " << t << " d[3];\n"
      << "  const " << t << " dt = temperature_C - " << p << "T0_C;\n"
      << "  for (i = 0; i < 3; ++i)\n"
      << "    d[i] = (measured_" << u << "[i] - (" << p << "b[i] + " << p << "b_T[i] * dt + " << p
      << "b_T2[i] * dt * dt)) / (1 + " << p << "s_T[i] * dt);\n"
      << "  for (i = 0; i < 3; ++i)\n"
      << "    corrected_" << u << "[i] = " << p << "M[i][0] * d[0] + " << p << "M[i][1] * d[1] + "
      << p << "M[i][2] * d[2];\n"
      << "}\n";
}

nlohmann::json thermal_json(const solver::ThermalResult& thermal) {
  const solver::ThermalFit& f = thermal.fit;
  return {{"order", solver::to_string(f.order)},
          {"T0_C", f.t0_c},
          {"b0", vec(f.b0)},
          {"b_T", vec(f.b1)},
          {"b_T2", vec(f.b2)},
          {"s_T", vec(f.s1)},
          {"b_T_std_error", vec(f.b1_se)},
          {"b_T2_std_error", vec(f.b2_se)},
          {"s_T_std_error", vec(f.s1_se)},
          {"points_C", thermal.points_c},
          {"range_C", {thermal.min_c, thermal.max_c}},
          {"preferred_order", solver::to_string(thermal.choice.order)},
          {"preferred_order_reason", thermal.choice.reason}};
}

std::string thermal_left_out(const solver::ThermalResult& thermal, const char* format) {
  const solver::ThermalFit& f = thermal.fit;
  // The offset the format drops at the farther end of the range: |b(T) - b0|.
  double worst = 0.0;
  for (double end : {thermal.min_c, thermal.max_c})
    worst = std::max(worst, (f.b_at(end) - f.b0).norm());
  std::ostringstream out;
  out.precision(3);
  out << "the fit has a thermal model (" << solver::to_string(f.order) << ", T0 = " << f.t0_c
      << " C): --format " << format << " carries its correction at T0 alone, so the offsets are "
      << worst << " nT off at the ends of the " << thermal.min_c << " .. " << thermal.max_c
      << " C fitted, plus the scale's tempco; --format c-header or json carry the model";
  return out.str();
}

void px4_thermal_rows(const solver::ThermalResult& thermal, int instance,
                      const std::function<void(const std::string&, double, int)>& row,
                      std::vector<std::string>& warnings) {
  constexpr double kNanoteslaPerGauss = 1e5;
  const solver::ThermalFit& f = thermal.fit;
  const std::string p = "TC_M" + std::to_string(instance) + "_";
  row("TC_M_ENABLE", 1, 6);
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::to_string(i);
    row(p + "X0_" + axis, 0.0, 9);
    row(p + "X1_" + axis, f.b1(i) / kNanoteslaPerGauss, 9);
    row(p + "X2_" + axis, f.b2(i) / kNanoteslaPerGauss, 9);
    row(p + "X3_" + axis, 0.0, 9);
  }
  row(p + "TREF", f.t0_c, 9);
  row(p + "TMIN", thermal.min_c, 9);
  row(p + "TMAX", thermal.max_c, 9);
  std::ostringstream id;
  id << p << "ID is not written: PX4 applies " << p
     << "* only to the magnetometer whose device id it holds, and none while it is 0; set it to "
        "the vehicle's CAL_MAG"
     << instance << "_ID. TC_M_ENABLE needs a reboot";
  warnings.push_back(id.str());
  const double span = std::max(std::abs(thermal.min_c - f.t0_c), std::abs(thermal.max_c - f.t0_c));
  const double ppm = 1e6 * f.s1.cwiseAbs().maxCoeff() * span;
  std::ostringstream scale;
  scale.precision(3);
  scale << "PX4 has no scale tempco: the fitted s_T (up to " << 1e6 * f.s1.cwiseAbs().maxCoeff()
        << " ppm/C) is not applied, a scale error of up to " << ppm << " ppm ("
        << ppm * 50000.0 * 1e-6 << " nT in a 50 000 nT field) at the ends of the " << thermal.min_c
        << " .. " << thermal.max_c
        << " C fitted; PX4 also holds the offsets at TMIN/TMAX outside that range";
  warnings.push_back(scale.str());
}

std::string certificate_temperature_text(const solver::ThermalResult& thermal) {
  const solver::ThermalFit& f = thermal.fit;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "calibrated from " << thermal.min_c << " to " << thermal.max_c << " C (points ";
  for (std::size_t i = 0; i < thermal.points_c.size(); ++i)
    out << (i ? ", " : "") << thermal.points_c[i];
  out << " C); holds over that range only. Model: offsets " << solver::to_string(f.order)
      << " and scale linear in T - T0, T0 = " << f.t0_c
      << " C (the correction above is at T0). Offset tempco [nT/C]:";
  out.precision(3);
  for (int i = 0; i < 3; ++i)
    out << (i ? "," : "") << " " << f.b1(i) << " (U " << 2.0 * f.b1_se(i) << ")";
  if (f.order == solver::ThermalOrder::kQuadratic) {
    out << "; curvature [nT/C^2]:";
    for (int i = 0; i < 3; ++i)
      out << (i ? "," : "") << " " << f.b2(i) << " (U " << 2.0 * f.b2_se(i) << ")";
  }
  out << "; scale tempco [ppm/C]:";
  out.precision(1);
  for (int i = 0; i < 3; ++i)
    out << (i ? "," : "") << " " << 1e6 * f.s1(i) << " (U " << 2e6 * f.s1_se(i) << ")";
  out << "; k = 2";
  return out.str();
}

}  // namespace rig::app::internal
