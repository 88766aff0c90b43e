// fit_attitude(): the affine model against the lab field turned into the sensor frame.
//
// The reference at attitude i is F_i = R_i^T B (R_i: sensor -> table, B: the lab field in the
// table frame), so Fm = A F + b holds with A = S C Q for a sensor Fm = S C Q F + o: the
// sensor's scale factors S and non-orthogonality C, and the rotation Q between the frame the
// kinematic chain assumes and the sensor's own. Everything after the references is the affine
// path of fit() (fit_gathered()); this file adds what is particular to attitudes: the refusals in
// their terms, the frame alignment and the lab field's own uncertainty.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "affine.h"
#include "angles.h"
#include "fit_data.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using internal::kDeg;
// 12 unknowns (eq. 15), 3 equations per attitude: as the affine path (fit_data.cpp).
constexpr int kMinAttitudes = 4;

std::string format_g(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string format_vec(const Vec3& v) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", v(0), v(1), v(2));
  return text;
}

ReadingColumns attitude_pairs(const std::vector<OrientedReading>& readings,
                              const Vec3& lab_field_nT) {
  ReadingColumns pairs;
  pairs.reserve(readings.size());
  for (const OrientedReading& r : readings) {
    if (!r.rotation.allFinite()) {
      throw DataError("reading '" + r.label + "' has a non-finite attitude rotation");
    }
    pairs.push_back(make_vector_pair(r.label, r.set, r.attitude,
                                     r.rotation.transpose() * (lab_field_nT + r.lab_variation_nT),
                                     r.measured_nT));
  }
  return pairs;
}

int count_fit_readings(const ReadingColumns& pairs) {
  int n = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) n += pairs.set(i) == ReadingSet::kFit ? 1 : 0;
  return n;
}

void refuse_too_few(int distinct) {
  throw DataError("attitude: " + std::to_string(distinct) +
                  " distinct fit attitudes; the model has 12 unknowns (3 equations per attitude, "
                  "the lab field turned into the sensor frame) and needs at least " +
                  std::to_string(kMinAttitudes));
}

// The affine path would refuse the same references (same spread, same thresholds: affine.h);
// this says it in terms of what the user can change, the attitudes. The plane's tilt is
// reported as atan(smallest / largest singular value of the centred R^T B): how far, seen from
// the middle of the references, they leave their best-fit plane; atan(kCoplanarRatio) is the
// limit. The field tips may lie on a cone (rotations about one axis that is not along B): its
// base is still one plane, and the plane's normal is the axis the attitudes turned about.
void refuse_undetermined(const internal::FitData& data) {
  // Counted only to refuse: quadratic in the readings.
  const auto n = [&] {
    return std::to_string(
        internal::count_distinct_attitudes(data, std::numeric_limits<int>::max()));
  };
  const int distinct = internal::count_distinct_attitudes(data, kMinAttitudes);
  if (distinct < kMinAttitudes) refuse_too_few(distinct);
  const internal::ReferenceSpread spread = internal::reference_spread(data.reference);
  if (spread.all_equal()) {
    throw DataError("attitude: the " + n() +
                    " fit attitudes only turn the sensor about the lab field: the sensor-frame "
                    "field R^T B is the same at each, so A and b are not determined; add "
                    "attitudes that turn the field's direction in the sensor");
  }
  if (spread.coplanar()) {
    throw DataError("attitude: the " + n() +
                    " fit attitudes turn the lab field through one plane only (all sensor-frame "
                    "fields R^T B within " +
                    format_g(std::atan(spread.ratio) * kDeg) + " degrees of one plane, normal " +
                    format_vec(spread.normal) +
                    " in the sensor frame; the fit needs them to leave it by more than " +
                    format_g(std::atan(internal::kCoplanarRatio) * kDeg) +
                    " degrees): add attitudes that tilt the sensor out of it");
  }
}

// An error dB of the lab field enters every reference as R^T dB. Its part along B changes |B|:
// the fit absorbs that into a scale of A without any residual, and every corrected total is
// then off by it. So when the field's stated uncertainty |std_error| (1 sigma of the vector,
// which bounds that of |B|) exceeds the total-field RMS error the fit reports on its own
// readings, that RMS overstates the accuracy: the lab field, not the sensor's noise, limits it.
void warn_of_lab_field_uncertainty(const LabField& lab, FitResult* result) {
  const double sigma_nT = lab.std_error_nT.norm();
  const double rms_nT = result->fit_set.after.rms;
  if (!(sigma_nT > 0) || sigma_nT <= rms_nT) return;
  result->warnings.push_back("the lab field's uncertainty (" + format_g(sigma_nT) +
                             " nT, 1 sigma, from " + (lab.source.empty() ? "?" : lab.source) +
                             ") exceeds the fit's RMS total-field error (" + format_g(rms_nT) +
                             " nT) and limits the fit's accuracy: an error of |B| scales A "
                             "without a residual");
}

}  // namespace

FitResult fit_attitude(const std::vector<OrientedReading>& readings, const FitOptions& options,
                       const std::string& chain) {
  const auto started = std::chrono::steady_clock::now();
  if (options.model != Model::kAttitude) {
    throw std::invalid_argument("fit_attitude(): options.model must be attitude, not " +
                                std::string(to_string(options.model)));
  }
  std::string error;
  if (!options.is_valid(&error)) throw std::invalid_argument("invalid fit options: " + error);

  const LabField& lab = *options.lab_field;
  const ReadingColumns pairs = attitude_pairs(readings, lab.field_nT);
  if (count_fit_readings(pairs) == 0) refuse_too_few(0);
  const internal::FitData data = internal::gather_fit_data(pairs, Model::kAttitude);
  refuse_undetermined(data);

  // From here on the affine path (internal::on_affine_path), robust losses, outliers and
  // cross-validation included.
  FitResult result = internal::fit_gathered(pairs, data, options);
  result.attitude = AttitudeModel{lab, frame_alignment(result.A), chain};
  warn_of_lab_field_uncertainty(lab, &result);
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace rig::solver
