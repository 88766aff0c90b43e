// Plane scans and the non-orthogonality matrix C (paper eqs. 1-4): recovery of known angles,
// the sinusoid fit, hysteresis and refusals.
#include "rig/solver/orthogonality.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace rig::solver {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// C written out independently of the library: y leans by a toward x in the xy plane, z leans
// by b toward x and c toward y; rows are the sensor axes' unit directions.
Mat3 c_from_angles(double a_deg, double b_deg, double c_deg) {
  const double sa = std::sin(a_deg * kRad);
  const double sb = std::sin(b_deg * kRad);
  const double sc = std::sin(c_deg * kRad);
  Mat3 c;
  c.row(0) = Vec3(1, 0, 0);
  c.row(1) = Vec3(sa, std::cos(a_deg * kRad), 0);
  c.row(2) = Vec3(sb, sc, std::sqrt(1 - sb * sb - sc * sc));
  return c;
}

// A lab field of 46 700 nT, dip 62 degrees, declination 8 degrees.
Vec3 lab_field() {
  const double total = 46700, dip = 62 * kRad, dec = 8 * kRad;
  return {total * std::cos(dip) * std::cos(dec), total * std::cos(dip) * std::sin(dec),
          total * std::sin(dip)};
}

struct ScanSetup {
  Mat3 c = Mat3::Identity();
  Vec3 scale{1.003, 0.997, 1.002};
  Vec3 offset_nT{35, -20, 12};
  double noise_nT = 0;
  double step_deg = 10;
  bool backward = true;
  double sense = 1;  // +1 or -1: which way the table turns
  unsigned seed = 1;
};

// Scan about each frame axis; the sensor is mounted differently for each so that the field is
// never along the rotation axis. m = diag(s) C f + o + noise.
std::vector<PlaneScan> make_scans(const ScanSetup& setup) {
  std::mt19937 rng(setup.seed);
  std::normal_distribution<double> noise(0.0, setup.noise_nT);
  const Vec3 b = lab_field();
  // The field in the sensor frame at phi = 0 for each scan (a tilt of the lab field).
  const std::vector<Vec3> f0{Eigen::AngleAxisd(1.1, Vec3::UnitY()) * b,
                             Eigen::AngleAxisd(-0.9, Vec3::UnitX()) * b, b};
  const std::vector<char> axes{'x', 'y', 'z'};
  std::vector<PlaneScan> scans;
  for (int k = 0; k < 3; ++k) {
    PlaneScan scan;
    scan.rotation_axis = axes[static_cast<std::size_t>(k)];
    const int steps = static_cast<int>(std::lround(360.0 / setup.step_deg));
    for (int pass = 0; pass < (setup.backward ? 2 : 1); ++pass) {
      for (int s = 0; s <= steps; ++s) {
        const double phi = (pass == 0 ? s : steps - s) * setup.step_deg;
        // The sensor turns by phi about axis k; the fixed field turns by -phi in its frame.
        const Mat3 r(Eigen::AngleAxisd(setup.sense * phi * kRad, Vec3::Unit(k)));
        const Vec3 f = r.transpose() * f0[static_cast<std::size_t>(k)];
        Vec3 m = setup.scale.asDiagonal() * (setup.c * f) + setup.offset_nT;
        for (int c = 0; c < 3; ++c) m(c) += noise(rng);
        scan.samples.push_back({phi, m, pass == 1});
      }
    }
    scans.push_back(scan);
  }
  return scans;
}

std::string data_error(const std::vector<PlaneScan>& scans) {
  try {
    fit_orthogonality(scans);
  } catch (const DataError& error) {
    return error.what();
  }
  return "";
}

TEST(SinusoidFit, ExactSinusoidIsExact) {
  std::vector<double> angles, values;
  for (double phi = 0; phi < 360; phi += 15) {
    angles.push_back(phi);
    values.push_back(2.0 + 3.0 * std::cos(phi * kRad) + 4.0 * std::sin(phi * kRad));
  }
  const SinusoidFit fit = fit_sinusoid(angles, values);
  EXPECT_EQ(fit.n, 24);
  EXPECT_NEAR(fit.offset_nT, 2.0, 1e-12);
  EXPECT_NEAR(fit.amplitude_nT, 5.0, 1e-12);
  EXPECT_NEAR(fit.phase_deg, std::atan2(4.0, 3.0) / kRad, 1e-10);  // 53.13 degrees
  EXPECT_NEAR(fit.rms_residual_nT, 0.0, 1e-12);
  EXPECT_NEAR(fit.phase_std_error_deg, 0.0, 1e-10);
}

TEST(SinusoidFit, StandardErrorsMatchTheory) {
  // Equally spaced full circle: var(a) = var(b) = 2 sigma^2 / n, so sd(A) = sigma sqrt(2/n) and
  // sd(theta) = sd(A) / A. Averaged over seeds the estimate is close to that.
  const double sigma = 2.0, amp = 1000.0;
  const int n = 72;
  double mean_sd_amp = 0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<double> angles, values;
    for (int i = 0; i < n; ++i) {
      angles.push_back(i * 5.0);
      values.push_back(amp * std::cos((i * 5.0 - 30) * kRad) + noise(rng));
    }
    const SinusoidFit fit = fit_sinusoid(angles, values);
    mean_sd_amp += fit.amplitude_std_error_nT / 20;
    EXPECT_NEAR(fit.phase_std_error_deg, fit.amplitude_std_error_nT / fit.amplitude_nT / kRad,
                1e-9);
  }
  EXPECT_NEAR(mean_sd_amp, sigma * std::sqrt(2.0 / n), 0.05 * sigma * std::sqrt(2.0 / n));
}

TEST(Orthogonality, NoiseFreeRecoversAnglesExactly) {
  ScanSetup setup;
  setup.c = c_from_angles(0.3, -0.2, 0.5);
  const OrthogonalityResult r = fit_orthogonality(make_scans(setup));
  EXPECT_NEAR(r.angles_deg(0), 0.3, 1e-6);
  EXPECT_NEAR(r.angles_deg(1), -0.2, 1e-6);
  EXPECT_NEAR(r.angles_deg(2), 0.5, 1e-6);
  EXPECT_LT((r.C - setup.c).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_EQ(r.scans.size(), 3u);
  EXPECT_EQ(r.scans[0].rotation_axis, 'x');
  EXPECT_EQ(r.scans[2].distinct_angles, 36);
  EXPECT_NEAR(r.scans[2].hysteresis.max_abs_all_nT, 0.0, 1e-9);
  // The angle between the x and y axes is 90 - a.
  EXPECT_NEAR(r.axis_angles_deg(0), 89.7, 1e-6);
}

TEST(Orthogonality, LargerAnglesAndEitherSenseAreExact) {
  // The inversion is exact, not small-angle; and the table's sense of rotation does not matter.
  for (double sense : {1.0, -1.0}) {
    ScanSetup setup;
    setup.c = c_from_angles(-4.0, 3.0, 2.5);
    setup.sense = sense;
    const OrthogonalityResult r = fit_orthogonality(make_scans(setup));
    EXPECT_NEAR(r.angles_deg(0), -4.0, 1e-6) << "sense " << sense;
    EXPECT_NEAR(r.angles_deg(1), 3.0, 1e-6) << "sense " << sense;
    EXPECT_NEAR(r.angles_deg(2), 2.5, 1e-6) << "sense " << sense;
  }
}

TEST(Orthogonality, NoisyScansRecoverAnglesWithinStandardErrors) {
  ScanSetup setup;
  setup.c = c_from_angles(0.3, -0.2, 0.5);
  setup.noise_nT = 1.0;
  setup.seed = 20261214;
  const OrthogonalityResult r = fit_orthogonality(make_scans(setup));
  const Vec3 truth(0.3, -0.2, 0.5);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.angle_std_error_deg(i), 0.0);
    EXPECT_LT(std::abs(r.angles_deg(i) - truth(i)), 4 * r.angle_std_error_deg(i)) << i;
    EXPECT_LT(std::abs(r.angles_deg(i) - truth(i)), 0.05) << i;
  }
  // Independent check of the error's size: phase sd ~ sigma / A sqrt(2 / n) per channel, two
  // channels per angle; the z scan's amplitude is the horizontal field, n = 74 samples.
  const double horizontal = 46700 * std::cos(62 * kRad);
  const double expected = std::sqrt(2.0) * 1.0 / horizontal * std::sqrt(2.0 / 74) / kRad;
  EXPECT_NEAR(r.angle_std_error_deg(0), expected, 0.3 * expected);
  for (const ScanFit& scan : r.scans) {
    for (const SinusoidFit& f : scan.channels) EXPECT_NEAR(f.rms_residual_nT, 1.0, 0.3);
  }
}

TEST(Hysteresis, IdenticalPassesAreZeroAndAnOffsetPassIsItsOffset) {
  ScanSetup setup;
  const std::vector<PlaneScan> scans = make_scans(setup);
  const Hysteresis same = scan_hysteresis(scans[2]);
  EXPECT_EQ(same.pairs, 37);
  EXPECT_NEAR(same.max_abs_all_nT, 0.0, 1e-9);
  EXPECT_NEAR(same.rms_all_nT, 0.0, 1e-9);

  PlaneScan shifted = scans[2];
  for (ScanSample& s : shifted.samples) {
    if (s.backward) s.measured_nT += Vec3::Constant(5.0);
  }
  const Hysteresis h = scan_hysteresis(shifted);
  EXPECT_NEAR(h.max_abs_all_nT, 5.0, 1e-9);
  EXPECT_NEAR(h.rms_all_nT, 5.0, 1e-9);
  EXPECT_NEAR(h.rms_nT(1), 5.0, 1e-9);
}

TEST(Hysteresis, NoBackwardPassIsReportedNotRefused) {
  ScanSetup setup;
  setup.backward = false;
  const OrthogonalityResult r = fit_orthogonality(make_scans(setup));
  EXPECT_EQ(r.scans[0].hysteresis.pairs, 0);
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_NE(r.warnings[0].find("no backward pass"), std::string::npos) << r.warnings[0];
}

TEST(OrthogonalityRefusal, MissingAxis) {
  std::vector<PlaneScan> scans = make_scans(ScanSetup{});
  scans.erase(scans.begin() + 1);
  EXPECT_EQ(data_error(scans),
            "no scan about y: C needs a plane scan about each of x, y and z (eqs. 1-3)");
}

TEST(OrthogonalityRefusal, DuplicateAndUnknownAxis) {
  std::vector<PlaneScan> scans = make_scans(ScanSetup{});
  scans[1].rotation_axis = 'x';
  EXPECT_NE(data_error(scans).find("two scan about x"), std::string::npos);
  scans[1].rotation_axis = 'q';
  EXPECT_NE(data_error(scans).find("rotation axis 'q'"), std::string::npos);
}

TEST(OrthogonalityRefusal, TooFewAngles) {
  ScanSetup setup;
  setup.step_deg = 60;  // 6 distinct angles (0 and 360 are one)
  EXPECT_EQ(data_error(make_scans(setup)),
            "scan about x has 6 distinct angles; at least 8 are needed to fit its sinusoids");
}

TEST(OrthogonalityRefusal, AnglesCoverTooLittleOfTheCircle) {
  std::vector<PlaneScan> scans = make_scans(ScanSetup{});
  std::vector<ScanSample> kept;
  for (const ScanSample& s : scans[2].samples) {
    if (s.angle_deg <= 150) kept.push_back(s);
  }
  scans[2].samples = kept;
  const std::string message = data_error(scans);
  EXPECT_NE(message.find("scan about z leaves a gap of 210"), std::string::npos) << message;
}

TEST(OrthogonalityRefusal, FieldAlongTheRotationAxis) {
  ScanSetup setup;
  std::vector<PlaneScan> scans = make_scans(setup);
  // Rebuild the z scan with the field exactly along z: channels x and y are constant.
  for (ScanSample& s : scans[2].samples) {
    s.measured_nT = setup.offset_nT + Vec3(0, 0, 46700);
  }
  const std::string message = data_error(scans);
  EXPECT_NE(message.find("scan about z: channel x has amplitude"), std::string::npos) << message;
  EXPECT_NE(message.find("near the rotation axis"), std::string::npos) << message;
}

}  // namespace
}  // namespace rig::solver
