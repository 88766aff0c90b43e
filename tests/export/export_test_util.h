// What the export tests share: synthetic sessions with a chosen correction, the session's raw
// readings as `rig --json show` gives them back, and readers of the exported parameter files.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"

namespace rig::testing {

// A reading pair read back from the store: the reference F and the raw carrier reading Fm, nT.
struct RawPair {
  std::string label;
  std::string set;
  Eigen::Vector3d reference;
  Eigen::Vector3d measured;
};

// Pairs of a session from `rig --json show ID` (reference and carrier steps by label).
inline std::vector<RawPair> raw_pairs(const nlohmann::json& show) {
  std::map<std::string, RawPair> by_label;
  std::vector<std::string> order;
  for (const auto& step : show.at("steps")) {
    const std::string label = step.at("label");
    const auto& m = step.at("mean_nT");
    const Eigen::Vector3d v(m[0].get<double>(), m[1].get<double>(), m[2].get<double>());
    if (!by_label.count(label)) order.push_back(label);
    RawPair& p = by_label[label];
    p.label = label;
    p.set = step.at("set");
    (step.at("phase") == "reference" ? p.reference : p.measured) = v;
  }
  std::vector<RawPair> out;
  for (const auto& l : order) out.push_back(by_label[l]);
  return out;
}

// A CSV session whose carrier reading is Fm = A F + b (+ a deterministic noise of a few nT),
// F = 48 000 nT over a Fibonacci cover of the sphere; every fourth attitude is held out.
inline std::string synthetic_csv(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, int n = 24,
                                 double noise_nT = 3.0) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d F =
        48000.0 * Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Eigen::Vector3d e(std::sin(1.7 * i), std::cos(2.3 * i), std::sin(0.9 * i + 1));
    const Eigen::Vector3d Fm = A * F + b + noise_nT * e;
    csv << "a" << i << ',' << (i % 4 == 3 ? "test" : "fit") << ',' << 10 * i << ",0,0," << F(0)
        << ',' << F(1) << ',' << F(2) << ',' << Fm(0) << ',' << Fm(1) << ',' << Fm(2) << '\n';
  }
  return csv.str();
}

inline Eigen::Matrix3d rotation_deg(double angle_deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

// NAME,VALUE lines (ArduPilot .param; '#' starts a comment).
inline std::map<std::string, double> read_ardupilot_params(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    EXPECT_NE(comma, std::string::npos) << line;
    out[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return out;
}

// QGroundControl .params: "vehicle-id<TAB>component-id<TAB>name<TAB>value<TAB>type".
inline std::map<std::string, double> read_qgc_params(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::istringstream cols(line);
    for (std::string f; std::getline(cols, f, '\t');) fields.push_back(f);
    EXPECT_EQ(fields.size(), 5u) << line;
    if (fields.size() != 5) continue;
    EXPECT_EQ(fields[0], "1");
    EXPECT_EQ(fields[1], "1");
    EXPECT_EQ(fields[4], "9");  // MAV_PARAM_TYPE_REAL32
    out[fields[2]] = std::stod(fields[3]);
  }
  return out;
}

// rig's own after error of each reading, by label, from the JSON export.
inline std::map<std::string, double> after_errors(const nlohmann::json& exported) {
  std::map<std::string, double> out;
  for (const auto& r : exported.at("readings")) out[r.at("label")] = r.at("after").get<double>();
  return out;
}

}  // namespace rig::testing
