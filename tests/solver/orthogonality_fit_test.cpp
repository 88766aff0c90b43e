// orthogonality_fit_result(): a plane-scan fit in the stored form of a fit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "attitude_simulation.h"
#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

OrthogonalityResult plane_scan_result() {
  OrthogonalityResult r;
  r.angles_deg = Vec3(0.3, -0.2, 0.1);
  r.angle_std_error_deg = Vec3(0.01, 0.02, 0.03);
  r.C = testing::non_orthogonality(0.3, -0.2, 0.1);
  r.axis_angles_deg = Vec3(89.7, 90.2, 89.9);
  r.scans.resize(3);
  r.scans[1].rotation_axis = 'y';
  r.warnings = {"scan about z: largest gap 95 degrees"};
  return r;
}

// The standard error of each entry of C by central differences of the convention, the angles'
// errors combined in quadrature: independent of the closed form the library uses.
Mat3 numerical_c_errors(const OrthogonalityResult& r) {
  const double h = 1e-4;
  Mat3 variance = Mat3::Zero();
  for (int k = 0; k < 3; ++k) {
    Vec3 up = r.angles_deg;
    Vec3 down = r.angles_deg;
    up(k) += h;
    down(k) -= h;
    const Mat3 dC = (testing::non_orthogonality(up(0), up(1), up(2)) -
                     testing::non_orthogonality(down(0), down(1), down(2))) /
                    (2 * h);
    variance += (dC * r.angle_std_error_deg(k)).cwiseAbs2();
  }
  return variance.cwiseSqrt();
}

TEST(OrthogonalityFitResult, PackagesTheAnglesAndCAsParameters) {
  const OrthogonalityResult r = plane_scan_result();
  const FitResult out = orthogonality_fit_result(r, 0.25);
  EXPECT_EQ(out.model, Model::kOrthogonality);
  EXPECT_EQ(out.loss, Loss::kL2);

  const std::vector<std::string> names{"a",   "b",   "c",   "C11", "C12", "C13",
                                       "C21", "C22", "C23", "C31", "C32", "C33"};
  ASSERT_EQ(out.parameters.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(out.parameters[i].name, names[i]);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out.parameters[static_cast<std::size_t>(k)].value, r.angles_deg(k));
    EXPECT_EQ(out.parameters[static_cast<std::size_t>(k)].std_error, r.angle_std_error_deg(k));
  }
  const Mat3 errors = numerical_c_errors(r);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Parameter& p = out.parameters[static_cast<std::size_t>(3 + 3 * i + j)];
      EXPECT_EQ(p.value, r.C(i, j)) << p.name;
      EXPECT_NEAR(p.std_error, errors(i, j), 1e-9) << p.name;
    }
  }

  ASSERT_TRUE(out.orthogonality);
  EXPECT_EQ(out.orthogonality->C, r.C);
  EXPECT_EQ(out.orthogonality->angles_deg, r.angles_deg);
  EXPECT_EQ(out.orthogonality->scans.size(), 3u);
  EXPECT_EQ(out.orthogonality->scans[1].rotation_axis, 'y');
  EXPECT_EQ(out.warnings, r.warnings);
  EXPECT_EQ(out.summary.algorithm, "linear least squares per sinusoid (eqs. 1-4)");
  EXPECT_EQ(out.summary.seconds, 0.25);
  EXPECT_TRUE(out.readings.empty());
  EXPECT_EQ(out.fit_set.before.n, 0);
  EXPECT_EQ(out.fit_set.after.n, 0);
  EXPECT_FALSE(out.attitude);
  EXPECT_FALSE(out.decomposition);
  EXPECT_EQ(out.M, Mat3::Identity());
}

}  // namespace
}  // namespace rig::solver
