// How well the measured directions cover the sphere (scalar model).
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "scalar.h"

namespace rig::solver::internal {
namespace {

// The centres of the 20 faces of a regular icosahedron are the vertices of a dodecahedron:
// (+-1, +-1, +-1), (0, +-1/phi, +-phi), (+-1/phi, +-phi, 0), (+-phi, 0, +-1/phi).
// A direction lies in the face whose centre it is closest to (largest dot product), since all
// faces are equidistant from the centre; the cells have equal area (4 pi / 20).
std::array<Vec3, kCoverageCells> face_centres() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double inv = 1.0 / phi;
  std::array<Vec3, kCoverageCells> centres;
  int k = 0;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      for (const double sz : {-1.0, 1.0}) centres[k++] = Vec3(sx, sy, sz);
    }
  }
  for (const double s1 : {-1.0, 1.0}) {
    for (const double s2 : {-1.0, 1.0}) {
      centres[k++] = Vec3(0, s1 * inv, s2 * phi);
      centres[k++] = Vec3(s1 * inv, s2 * phi, 0);
      centres[k++] = Vec3(s2 * phi, 0, s1 * inv);
    }
  }
  for (Vec3& c : centres) c.normalize();
  return centres;
}

}  // namespace

void CoverageCells::add(const Vec3& direction) {
  static const std::array<Vec3, kCoverageCells> kCentres = face_centres();
  int best = 0;
  double best_dot = -2;
  for (int f = 0; f < kCoverageCells; ++f) {
    const double dot = kCentres[f].dot(direction);
    if (dot > best_dot) {
      best_dot = dot;
      best = f;
    }
  }
  if (!hit_[best]) ++count_;
  hit_[best] = true;
}

double sphere_coverage(const Columns3& measured, const Vec3& b) {
  CoverageCells cells;
  for (Eigen::Index i = 0; i < measured.cols() && !cells.full(); ++i)
    cells.add(measured.col(i) - b);
  return cells.share();
}

}  // namespace rig::solver::internal
