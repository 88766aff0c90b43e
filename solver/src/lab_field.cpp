// estimate_lab_field(): the lab field from an ideal sensor's readings and the attitudes'
// rotations. Each reading gives one estimate B_i = R_i Fr_i in the table frame; their mean is
// the field, and their scatter says how well the stated attitudes (and the kinematic chain)
// explain the readings: a wrong chain or a sensor mounted askew shows as large residuals.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "angles.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using internal::kDeg;

// B_i = R_i Fr_i, one column per reading, in the readings' order.
Eigen::Matrix3Xd table_frame_fields(const std::vector<OrientedReading>& readings) {
  Eigen::Matrix3Xd fields(3, static_cast<Eigen::Index>(readings.size()));
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const OrientedReading& r = readings[i];
    if (!r.rotation.allFinite() || !r.measured_nT.allFinite()) {
      throw DataError("reading '" + r.label + "' has a non-finite rotation or field value");
    }
    fields.col(static_cast<Eigen::Index>(i)) = r.rotation * r.measured_nT;
  }
  return fields;
}

// Angle between two vectors, degrees, by atan2 (precise for small angles).
double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDeg;
}

}  // namespace

LabFieldEstimate estimate_lab_field(const std::vector<OrientedReading>& readings,
                                    const std::string& source) {
  if (readings.size() < 2) {
    throw DataError(
        "the lab field needs at least 2 readings to estimate it and its standard "
        "error; got " +
        std::to_string(readings.size()));
  }
  const Eigen::Matrix3Xd fields = table_frame_fields(readings);
  const auto n = static_cast<double>(fields.cols());
  LabFieldEstimate estimate;
  estimate.n = static_cast<int>(fields.cols());
  estimate.lab_field.source = source;
  const Vec3 mean = fields.rowwise().mean();
  estimate.lab_field.field_nT = mean;
  const Eigen::Matrix3Xd deviations = fields.colwise() - mean;
  // Standard error of the mean per axis: sample standard deviation (n - 1) over sqrt(n).
  const Vec3 variance = deviations.rowwise().squaredNorm() / (n - 1);
  estimate.lab_field.std_error_nT = (variance / n).cwiseSqrt();

  double sum_squares = 0;
  double sum_angle_squares = 0;
  for (Eigen::Index i = 0; i < fields.cols(); ++i) {
    const double residual = deviations.col(i).norm();
    estimate.residual_nT.push_back(residual);
    estimate.max_residual_nT = std::max(estimate.max_residual_nT, residual);
    sum_squares += residual * residual;
    const double angle = angle_deg(fields.col(i), mean);
    sum_angle_squares += angle * angle;
  }
  estimate.rms_residual_nT = std::sqrt(sum_squares / n);
  estimate.rms_angle_deg = std::sqrt(sum_angle_squares / n);
  return estimate;
}

}  // namespace rig::solver
