// compose_corrections(): the sensor's own calibration after the carrier compensation, as one
// correction (fit.h, Composition):
//   F^ = M_s (M_c (Fm - b_c) - b_s) = M_s M_c (Fm - b_c - M_c^-1 b_s) = M (Fm - b).
// Why it is right (drivers/include/rig/drivers/magnetic_truth.h): the reference reading is
// Fr = S C F + o and the carrier reading Fm = S (K (C F + Fc) + Fc) + o, so the carrier fit on
// (Fr, Fm) maps Fm back to Fr, and the sensor's calibration maps Fr to F.
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

void check_inputs(const FitResult& sensor, const FitResult& carrier,
                  const std::vector<ReadingPair>& pairs, double true_total_nT) {
  if (sensor.model != Model::kAttitude && sensor.model != Model::kScalar) {
    throw std::invalid_argument(
        "compose_corrections(): the sensor's calibration must be model attitude or scalar, not " +
        std::string(to_string(sensor.model)));
  }
  if (carrier.model != Model::kAffine) {
    throw std::invalid_argument(
        "compose_corrections(): the carrier compensation must be model affine, not " +
        std::string(to_string(carrier.model)));
  }
  if (!(std::isfinite(true_total_nT) && true_total_nT > 0)) {
    throw std::invalid_argument("compose_corrections(): the true total field must be > 0 nT");
  }
  for (const ReadingPair& pair : pairs) {
    if (!pair.has_reference_vector()) {
      throw std::invalid_argument("compose_corrections(): reading '" + pair.label +
                                  "' has no reference vector: the sensor stage needs the raw "
                                  "reference reading");
    }
  }
}

// Total-field errors |F^| - T of one stage, split by set.
template <typename Correct>
CompositionStage stage(const std::string& name, const std::vector<ReadingPair>& pairs,
                       double true_total_nT, Correct&& corrected) {
  std::vector<double> fit_errors;
  std::vector<double> test_errors;
  for (const ReadingPair& pair : pairs) {
    const double error = corrected(pair).norm() - true_total_nT;
    (pair.set == ReadingSet::kFit ? fit_errors : test_errors).push_back(error);
  }
  return {name, summarize(fit_errors), summarize(test_errors)};
}

}  // namespace

Composition compose_corrections(const FitResult& sensor, const FitResult& carrier,
                                const std::vector<ReadingPair>& pairs, double true_total_nT,
                                const std::string& sensor_source) {
  check_inputs(sensor, carrier, pairs, true_total_nT);
  const Mat3& M_s = sensor.M;
  const Vec3& b_s = sensor.b;
  const Mat3& M_c = carrier.M;
  const Vec3& b_c = carrier.b;
  const Eigen::FullPivLU<Mat3> carrier_lu(M_c);
  if (!carrier_lu.isInvertible()) {
    throw std::invalid_argument("compose_corrections(): the carrier's M is singular");
  }

  Composition c;
  c.sensor_model = sensor.model;
  c.sensor_source = sensor_source;
  c.sensor_M = M_s;
  c.sensor_b = b_s;
  c.M = M_s * M_c;
  c.b = b_c + carrier_lu.solve(b_s);

  const double T = true_total_nT;
  c.stages.push_back(stage("raw", pairs, T, [](const ReadingPair& p) { return p.measured_nT; }));
  c.stages.push_back(stage("sensor", pairs, T, [&](const ReadingPair& p) {
    return correct(M_s, b_s, *p.reference_nT);
  }));
  c.stages.push_back(stage("carrier", pairs, T,
                           [&](const ReadingPair& p) { return correct(M_c, b_c, p.measured_nT); }));
  c.stages.push_back(stage("composed", pairs, T,
                           [&](const ReadingPair& p) { return correct(c.M, c.b, p.measured_nT); }));
  return c;
}

}  // namespace rig::solver
