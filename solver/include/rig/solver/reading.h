// Value types shared by every layer: what a calibration reading is.
// Units: fields in nT, angles in degrees (DESIGN.md, "Conventions").
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rig::solver {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The commanded angles of the turntable's outer, middle and inner axes, as in the paper's
// tables: (phi, gamma, theta), degrees.
struct Attitude {
  double phi_deg = 0;
  double gamma_deg = 0;
  double theta_deg = 0;
  friend bool operator==(const Attitude&, const Attitude&) = default;
};

// Which readings a fit may use. `test` readings are held out and only evaluated.
enum class ReadingSet { kFit, kTest };
std::string_view to_string(ReadingSet set);
std::optional<ReadingSet> reading_set_from_string(std::string_view text);

// One attitude's pair: the field without the carrier (the reference F, a vector, or only its
// total when a scalar instrument or a site value is all there is) and the field the sensor
// measured with the carrier (Fm). Paper eq. 15: Fm = A F + b.
struct ReadingPair {
  std::string label;
  ReadingSet set = ReadingSet::kFit;
  Attitude attitude;
  std::optional<Vec3> reference_nT;    // F; absent for scalar-only references
  double reference_total_nT = 0;       // |F|; equals reference_nT->norm() when that is given
  Vec3 measured_nT = Vec3::Zero();     // Fm

  bool has_reference_vector() const { return reference_nT.has_value(); }
};

// Builds a pair from a reference vector; the total is derived from it.
ReadingPair make_vector_pair(std::string label, ReadingSet set, Attitude attitude,
                             const Vec3& reference_nT, const Vec3& measured_nT);
// Builds a pair whose reference is a total field only.
ReadingPair make_scalar_pair(std::string label, ReadingSet set, Attitude attitude,
                             double reference_total_nT, const Vec3& measured_nT);

}  // namespace rig::solver
