#include "export/px4_thresholds.h"

#include <cmath>
#include <cstdio>

#include "export/export_common.h"

namespace rig::app::internal {

namespace {

using solver::Mat3;
using solver::Vec3;

constexpr double kNanoteslaPerGauss = 1e5;

// PX4's matrix::Vector::longerThan(), in float as the vehicle computes it.
bool longer_than(const Vec3& change, float threshold) {
  const float x = static_cast<float>(change(0));
  const float y = static_cast<float>(change(1));
  const float z = static_cast<float>(change(2));
  return x * x + y * y + z * z > threshold * threshold;
}

struct Group {
  const char* suffix;  // OFF, SCALE, ODIAG
  Vec3 change;         // from Reset()'s default
  float threshold;
};

std::string fixed(double value, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string general(double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

struct VehicleError {
  double rms_nT = 0, max_abs_nT = 0, file_rms_nT = 0;
  int n = 0;
};

// The vehicle's total-field errors with the kept defaults, over the fit's non-outlier readings.
VehicleError vehicle_error(const Report& report, const RawReadings& raw, const Px4Values& v,
                           const Mat3& symmetric, bool keep_offsets, bool keep_scale,
                           bool keep_off_diagonal) {
  Mat3 scale = symmetric;
  if (keep_scale) scale.diagonal().setOnes();
  if (keep_off_diagonal) {
    const Vec3 d = scale.diagonal();
    scale = d.asDiagonal();
  }
  const Vec3 offset_G = keep_offsets ? Vec3::Zero() : v.offsets_G;
  VehicleError e;
  double sum = 0, file_sum = 0;
  for (const ReadingTruth& t : reading_truths(report, raw)) {
    if (t.reading->outlier) continue;
    const Vec3 raw_G = *t.measured_nT / kNanoteslaPerGauss;
    const double vehicle = (scale * (raw_G - offset_G)).norm() * kNanoteslaPerGauss - t.truth_nT;
    const double file =
        (symmetric * (raw_G - v.offsets_G)).norm() * kNanoteslaPerGauss - t.truth_nT;
    sum += vehicle * vehicle;
    file_sum += file * file;
    e.max_abs_nT = std::max(e.max_abs_nT, std::abs(vehicle));
    ++e.n;
  }
  if (e.n > 0) {
    e.rms_nT = std::sqrt(sum / e.n);
    e.file_rms_nT = std::sqrt(file_sum / e.n);
  }
  return e;
}

}  // namespace

const std::vector<Px4Rule>& px4_rules() {
  static const std::vector<Px4Rule> rules = {
      {"the older PX4 versions (threshold 0.01 for offsets, scale and off-diagonals)", 0.01f, 0.01f,
       0.01f},
      {"the newer PX4 versions (threshold 0.005 G for offsets, 0.01 for scale and "
       "off-diagonals)",
       0.005f, 0.01f, 0.01f},
  };
  return rules;
}

std::vector<std::string> px4_kept_defaults(const Report& report, const RawReadings& raw,
                                           const std::string& prefix, const Px4Values& values,
                                           const Mat3& symmetric) {
  std::vector<std::string> warnings;
  std::vector<std::string> said;  // one warning for rules that keep the same groups
  for (const Px4Rule& rule : px4_rules()) {
    const Group groups[3] = {{"OFF", values.offsets_G, rule.offset_G},
                             {"SCALE", values.scale - Vec3::Ones(), rule.scale},
                             {"ODIAG", values.off_diagonal, rule.off_diagonal}};
    bool kept[3];
    std::string names, distances, key;
    for (int g = 0; g < 3; ++g) {
      kept[g] = !longer_than(groups[g].change, groups[g].threshold);
      if (!kept[g]) continue;
      for (const char* axis : {"X", "Y", "Z"})
        names += (names.empty() ? "" : ", ") + prefix + axis + groups[g].suffix;
      distances += std::string(distances.empty() ? "" : "; ") + groups[g].suffix + " " +
                   general(groups[g].change.norm()) + " against " + general(groups[g].threshold);
      key += groups[g].suffix;
    }
    if (key.empty()) continue;
    const VehicleError e = vehicle_error(report, raw, values, symmetric, kept[0], kept[1], kept[2]);
    const std::string text =
        " keep the defaults of " + names + ": their change from the default (" + distances +
        ") is within the threshold of set_offset()/set_scale()/set_offdiagonal() in "
        "src/lib/sensor_calibration/Magnetometer.cpp. The vehicle's total-field error is then " +
        fixed(e.rms_nT, 1) + " nT RMS (max " + fixed(e.max_abs_nT, 1) + " nT) over the fit's " +
        std::to_string(e.n) + " readings, where the file's values give " + fixed(e.file_rms_nT, 1) +
        " nT";
    bool same = false;
    for (std::size_t i = 0; i < said.size(); ++i) {
      if (said[i] != key) continue;
      warnings[i] = "every PX4 version (the older and the newer thresholds)" + text;
      same = true;
    }
    if (same) continue;
    said.push_back(key);
    warnings.push_back(std::string(rule.versions) + text);
  }
  return warnings;
}

}  // namespace rig::app::internal
