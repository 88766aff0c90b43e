// orthogonality_fit_result(): a plane-scan fit (orthogonality.h) in the form every stored fit
// has, so that sessions, reports and the store treat it like any other fit.
#include <cmath>
#include <numbers>
#include <string>

#include "angles.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

using internal::kRad;

// First-order standard errors of C's entries from those of the angles (orthogonality.h):
//   C21 = sin a, C22 = cos a, C31 = sin b, C32 = sin c, C33 = sqrt(1 - sin^2 b - sin^2 c);
// the other entries are fixed by the convention (0 or 1). The angles' errors are taken as
// independent: a comes from its own scan, and b and c, though both made from d_x and d_y, are
// correlated only at second order in the angles.
Mat3 c_std_errors(const OrthogonalityResult& r) {
  const double a = r.angles_deg(0) * kRad;
  const double b = r.angles_deg(1) * kRad;
  const double c = r.angles_deg(2) * kRad;
  const Vec3 sigma = r.angle_std_error_deg * kRad;
  Mat3 e = Mat3::Zero();
  e(1, 0) = std::abs(std::cos(a)) * sigma(0);
  e(1, 1) = std::abs(std::sin(a)) * sigma(0);
  e(2, 0) = std::abs(std::cos(b)) * sigma(1);
  e(2, 1) = std::abs(std::cos(c)) * sigma(2);
  // dC33 = -(sin b cos b db + sin c cos c dc) / C33.
  const double c33 = r.C(2, 2);
  if (c33 > 0) {
    e(2, 2) =
        std::hypot(std::sin(b) * std::cos(b) * sigma(1), std::sin(c) * std::cos(c) * sigma(2)) /
        c33;
  }
  return e;
}

}  // namespace

FitResult orthogonality_fit_result(const OrthogonalityResult& result, double seconds) {
  FitResult out;
  out.model = Model::kOrthogonality;
  out.loss = Loss::kL2;
  const char* angle_names[] = {"a", "b", "c"};
  for (int k = 0; k < 3; ++k) {
    out.parameters.push_back({angle_names[k], result.angles_deg(k), result.angle_std_error_deg(k)});
  }
  const Mat3 c_errors = c_std_errors(result);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out.parameters.push_back(
          {"C" + std::to_string(i + 1) + std::to_string(j + 1), result.C(i, j), c_errors(i, j)});
    }
  }
  out.orthogonality = result;
  out.warnings = result.warnings;
  out.summary.algorithm = "linear least squares per sinusoid (eqs. 1-4)";
  out.summary.seconds = seconds;
  out.summary.end_state = "closed form (linear least squares)";
  out.summary.converged = true;
  return out;
}

}  // namespace rig::solver
