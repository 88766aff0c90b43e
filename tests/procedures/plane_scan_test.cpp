// Plane scans: labels, how each sensor axis is turned on a given rig (checked independently
// through attitude_rotation), the parser's refusals and the planner's model and ordering rules.
#include "rig/procedures/plane_scan.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "procedure_test_util.h"
#include "rig/procedures/plan.h"

namespace rig::procedures {
namespace {

using testing::default_profile;
using testing::has_problem;
using testing::kHeader;
using testing::parse_problems;

constexpr double kDegToRad = std::numbers::pi / 180.0;

PlaneScanGenerator generator(double step = 30.0, std::string axes = "xyz", bool backward = true) {
  PlaneScanGenerator g;
  g.step_deg = step;
  g.axes = std::move(axes);
  g.backward = backward;
  g.line = 7;
  return g;
}

Eigen::Vector3d unit(char axis) { return Eigen::Vector3d::Unit(axis - 'x'); }

// The rotation of `a` relative to `first`, in the sensor frame: R_0^T R_i.
Eigen::Matrix3d relative(const drivers::RigProfile& profile, const drivers::Attitude& first,
                         const drivers::Attitude& a) {
  return drivers::attitude_rotation(profile.kinematics, first).transpose() *
         drivers::attitude_rotation(profile.kinematics, a);
}

// The attitudes of one axis' scan, in order.
std::vector<PlannedAttitude> scan_of(const std::vector<PlannedAttitude>& all, char axis) {
  std::vector<PlannedAttitude> out;
  for (const PlannedAttitude& a : all)
    if (parse_scan_label(a.label)->axis == axis) out.push_back(a);
  return out;
}

// Every attitude of the scan about `axis` is the first one turned about +-e_axis by the angle
// its label says, with one sense for the whole scan: an independent check of the tipping.
void expect_turns_about(const drivers::RigProfile& profile, const std::vector<PlannedAttitude>& all,
                        char axis) {
  const auto scan = scan_of(all, axis);
  ASSERT_FALSE(scan.empty()) << axis;
  int sense = 0;
  for (const PlannedAttitude& a : scan) {
    const double angle = parse_scan_label(a.label)->angle_deg * kDegToRad;
    const Eigen::Matrix3d r = relative(profile, scan.front().attitude, a.attitude);
    const Eigen::Matrix3d plus = Eigen::AngleAxisd(angle, unit(axis)).toRotationMatrix();
    const Eigen::Matrix3d minus = Eigen::AngleAxisd(-angle, unit(axis)).toRotationMatrix();
    const bool is_plus = (r - plus).norm() < 1e-9, is_minus = (r - minus).norm() < 1e-9;
    ASSERT_TRUE(is_plus || is_minus) << a.label << ":\n" << r;
    // At 0 and 180 both senses agree; elsewhere the sense must not change within the scan.
    if (is_plus != is_minus) {
      const int here = is_plus ? 1 : -1;
      if (sense == 0) sense = here;
      EXPECT_EQ(here, sense) << a.label;
    }
  }
}

TEST(ScanLabel, RoundTripsForWholeAndFractionalSteps) {
  EXPECT_EQ(scan_label('x', 0, false, 30), "scan-x-f000");
  EXPECT_EQ(scan_label('x', 30, false, 30), "scan-x-f030");
  EXPECT_EQ(scan_label('y', 360, false, 30), "scan-y-f360");
  EXPECT_EQ(scan_label('z', 330, true, 30), "scan-z-b330");
  EXPECT_EQ(scan_label('z', 7.5, false, 7.5), "scan-z-f007.5");
  EXPECT_EQ(scan_label('z', 15, true, 7.5), "scan-z-b015.0");
  EXPECT_EQ(scan_label('x', 0.25, false, 0.25), "scan-x-f000.25");
  for (double step : {30.0, 45.0, 7.5, 0.25, 1.0}) {
    for (double angle = 0; angle <= 360; angle += step) {
      for (bool backward : {false, true}) {
        for (char axis : {'x', 'y', 'z'}) {
          const std::string label = scan_label(axis, angle, backward, step);
          const auto point = parse_scan_label(label);
          ASSERT_TRUE(point.has_value()) << label;
          EXPECT_EQ(point->axis, axis) << label;
          EXPECT_NEAR(point->angle_deg, angle, 1e-9) << label;
          EXPECT_EQ(point->backward, backward) << label;
        }
      }
    }
  }
}

TEST(ScanLabel, OtherLabelsAreNotScanPoints) {
  for (const char* label : {"t1",
                            "",
                            "scan",
                            "scan-",
                            "scan-x",
                            "scan-x-",
                            "scan-x-f",
                            "scan-w-f000",
                            "scan-x-f12",
                            "scan-x-g030",
                            "scan-X-f030",
                            "scan-x-f0300",
                            "scan-x-f361",
                            "scan-x-f030.",
                            "scan-x-f030.1234567",
                            "scan-x-f03a",
                            "scan-xf030",
                            "scan-x-f 30",
                            "s01",
                            "xscan-x-f000"})
    EXPECT_FALSE(parse_scan_label(label).has_value()) << label;
  const auto point = parse_scan_label("scan-y-b007.5");
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->axis, 'y');
  EXPECT_DOUBLE_EQ(point->angle_deg, 7.5);
  EXPECT_TRUE(point->backward);
}

TEST(PlaneScanAttitudes, DefaultProfileScansEveryAxisForwardThenBack) {
  const auto a = plane_scan_attitudes(generator(), default_profile(), "test.toml");
  ASSERT_EQ(a.size(), 3u * (13 + 12));
  EXPECT_EQ(a.front().label, "scan-x-f000");
  EXPECT_EQ(a[1].label, "scan-x-f030");
  EXPECT_EQ(a[12].label, "scan-x-f360");
  EXPECT_EQ(a[13].label, "scan-x-b330");
  EXPECT_EQ(a[24].label, "scan-x-b000");
  EXPECT_EQ(a[25].label, "scan-y-f000");
  EXPECT_EQ(a[50].label, "scan-z-f000");
  EXPECT_EQ(a.back().label, "scan-z-b000");
  for (const PlannedAttitude& p : a) {
    EXPECT_EQ(p.line, 7);
    EXPECT_EQ(p.set, solver::ReadingSet::kFit);
    for (std::size_t axis = 0; axis < 3; ++axis)
      EXPECT_TRUE(default_profile().turntable.limits[axis].allows(p.attitude[axis])) << p.label;
  }
}

TEST(PlaneScanAttitudes, DefaultProfileTipsTheHeadingAxisOntoXAndY) {
  // Outer +z continuous, middle +x and inner +y within +-90: z by (phi, 0, 0), x by
  // (phi, 0, 90), y by (phi, 90, 0), phi going round.
  const auto a = plane_scan_attitudes(generator(), default_profile(), "test.toml");
  const auto x = scan_of(a, 'x'), y = scan_of(a, 'y'), z = scan_of(a, 'z');
  EXPECT_EQ(x[3].attitude.phi_deg, 90);
  EXPECT_EQ(x[3].attitude.gamma_deg, 0);
  EXPECT_EQ(x[3].attitude.theta_deg, 90);
  EXPECT_EQ(y[3].attitude.gamma_deg, 90);
  EXPECT_EQ(y[3].attitude.theta_deg, 0);
  EXPECT_EQ(z[3].attitude.gamma_deg, 0);
  EXPECT_EQ(z[3].attitude.theta_deg, 0);
  EXPECT_EQ(z[12].attitude.phi_deg, 360);
  EXPECT_EQ(z[13].attitude.phi_deg, 330);
  for (char axis : {'x', 'y', 'z'}) expect_turns_about(default_profile(), a, axis);
}

TEST(PlaneScanAttitudes, AnotherChainTipsTheOtherAxes) {
  // Middle +y, inner -x: now y is reached by tipping the inner axis, x by the middle one.
  drivers::RigProfile profile = default_profile();
  profile.kinematics.links[1] = {drivers::SensorAxis::kY, 1};
  profile.kinematics.links[2] = {drivers::SensorAxis::kX, -1};
  const auto a = plane_scan_attitudes(generator(45), profile, "test.toml");
  ASSERT_EQ(a.size(), 3u * (9 + 8));
  EXPECT_EQ(std::abs(scan_of(a, 'x')[1].attitude.gamma_deg), 90);
  EXPECT_EQ(std::abs(scan_of(a, 'y')[1].attitude.theta_deg), 90);
  for (char axis : {'x', 'y', 'z'}) expect_turns_about(profile, a, axis);
}

TEST(PlaneScanAttitudes, ContinuousMiddleAxisScansXDirectly) {
  drivers::RigProfile profile = default_profile();
  profile.turntable.limits[1].continuous = true;
  const auto motion = scan_motion('x', profile, nullptr);
  ASSERT_TRUE(motion.has_value());
  EXPECT_EQ(motion->table_axis, 1u);
  EXPECT_EQ(motion->sense, 1);
  const auto x = scan_of(plane_scan_attitudes(generator(30, "x"), profile, "test.toml"), 'x');
  ASSERT_EQ(x.size(), 25u);
  for (const PlannedAttitude& p : x) {
    EXPECT_EQ(p.attitude.phi_deg, 0) << p.label;
    EXPECT_EQ(p.attitude.theta_deg, 0) << p.label;
    EXPECT_DOUBLE_EQ(p.attitude.gamma_deg, parse_scan_label(p.label)->angle_deg) << p.label;
  }
  expect_turns_about(profile, x, 'x');
}

TEST(PlaneScanAttitudes, LimitsThatIncludeAFullTurnCountAsOne) {
  drivers::RigProfile profile = default_profile();
  profile.turntable.limits[0] = {false, -10.0, 370.0, 30.0, 60.0, 0.01};
  const auto motion = scan_motion('z', profile, nullptr);
  ASSERT_TRUE(motion.has_value());
  EXPECT_EQ(motion->table_axis, 0u);
}

TEST(PlaneScanAttitudes, RigWithoutAFullTurnAxisRefusesAtTheGeneratorsLine) {
  drivers::RigProfile profile = default_profile();
  profile.turntable.limits[0] = {false, -180.0, 180.0, 30.0, 60.0, 0.01};
  try {
    plane_scan_attitudes(generator(30, "xz"), profile, "test.toml");
    FAIL() << "no error";
  } catch (const ProcedureError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();  // both axes
    EXPECT_TRUE(has_problem(e.problems(), 7,
                            "plane scan: sensor axis x cannot be turned through 360 degrees on "
                            "rig 'rig-sim': none of its axes turns through 0 .. 360"));
    EXPECT_NE(std::string(e.what()).find("test.toml:7: plane scan: sensor axis z"),
              std::string::npos);
  }
  // And through plan(), as `rig validate` sees it.
  const Procedure p = parse_procedure(kHeader +
                                          "[fit]\nmodel = \"orthogonality\"\n"      // 4, 5
                                          "[[generate]]\nkind = \"plane-scan\"\n",  // 6, 7
                                      "test.toml");
  const PlanOutcome o = check_plan(p, profile);
  EXPECT_FALSE(o.plan.has_value());
  EXPECT_TRUE(has_problem(o.errors, 6, "sensor axis y cannot be turned through 360 degrees"));
}

TEST(PlaneScanAttitudes, FullTurnAxisThatCannotBeTippedOntoTheAxisRefuses) {
  // Tilt axes stopped at +-45: the heading axis can only scan z.
  drivers::RigProfile profile = default_profile();
  profile.turntable.limits[1].min_deg = profile.turntable.limits[2].min_deg = -45;
  profile.turntable.limits[1].max_deg = profile.turntable.limits[2].max_deg = 45;
  EXPECT_TRUE(scan_motion('z', profile, nullptr).has_value());
  std::string why;
  EXPECT_FALSE(scan_motion('x', profile, &why).has_value());
  EXPECT_NE(why.find("only phi (+z) turns through 0 .. 360"), std::string::npos) << why;
  EXPECT_NE(why.find("brings it onto sensor x"), std::string::npos) << why;
}

TEST(PlaneScanAttitudes, FractionalStepAndNoReturnPass) {
  const auto a = plane_scan_attitudes(generator(7.5, "z", false), default_profile(), "t");
  ASSERT_EQ(a.size(), 49u);
  EXPECT_EQ(a[1].label, "scan-z-f007.5");
  EXPECT_EQ(a.back().label, "scan-z-f360.0");
  EXPECT_EQ(a.back().attitude.phi_deg, 360);
}

TEST(ParsePlaneScan, KeysAndDefaults) {
  const Procedure p = parse_procedure(kHeader + "[[generate]]\nkind = \"plane-scan\"\n" +
                                          "[[generate]]\nkind = \"plane-scan\"\nstep = 7.5\n"
                                          "axes = [\"z\"]\nbackward = false\nset = \"test\"\n"
                                          "[fit]\nmodel = \"orthogonality\"\n",
                                      "test.toml");
  EXPECT_TRUE(p.needs_profile());
  EXPECT_TRUE(p.attitudes.empty());
  EXPECT_EQ(p.fit.model, solver::Model::kOrthogonality);
  ASSERT_EQ(p.plane_scan_generators.size(), 2u);
  const PlaneScanGenerator& first = p.plane_scan_generators[0];
  EXPECT_EQ(first.step_deg, 30.0);
  EXPECT_EQ(first.axes, "xyz");
  EXPECT_TRUE(first.backward);
  EXPECT_EQ(first.set, solver::ReadingSet::kFit);
  EXPECT_EQ(first.line, 4);
  const PlaneScanGenerator& second = p.plane_scan_generators[1];
  EXPECT_EQ(second.step_deg, 7.5);
  EXPECT_EQ(second.axes, "z");
  EXPECT_FALSE(second.backward);
  EXPECT_EQ(second.set, solver::ReadingSet::kTest);
  EXPECT_EQ(second.points_per_axis(), 49);
}

TEST(ParsePlaneScan, BadStepsAndAxesAreRefusedAtTheirLines) {
  const auto problems = parse_problems(kHeader +
                                       "[[generate]]\nkind = \"plane-scan\"\nstep = 25\n"   // 4..6
                                       "[[generate]]\nkind = \"plane-scan\"\nstep = 180\n"  // 7..9
                                       "[[generate]]\nkind = \"plane-scan\"\nstep = 0\n"  // 10..12
                                       "[[generate]]\nkind = \"plane-scan\"\n"            // 13, 14
                                       "axes = [\"x\", \"x\"]\n"                          // 15
                                       "[[generate]]\nkind = \"plane-scan\"\n"            // 16, 17
                                       "axes = [\"w\"]\n"                                 // 18
                                       "[[generate]]\nkind = \"plane-scan\"\n"            // 19, 20
                                       "axes = []\nstep = \"30\"\nprefix = \"p\"\n");     // 21..23
  EXPECT_TRUE(has_problem(problems, 6,
                          "'generate[1].step' must divide 360 degrees into a whole number of "
                          "steps (e.g. 30, 15, 7.5): 360 / step = 14.4"));
  EXPECT_TRUE(has_problem(problems, 9, "'generate[2].step' must be at least 0.1 and below 180"));
  EXPECT_TRUE(has_problem(problems, 12, "'generate[3].step' must be at least 0.1"));
  EXPECT_TRUE(has_problem(problems, 15, "'generate[4].axes' repeats \"x\""));
  EXPECT_TRUE(
      has_problem(problems, 18, "'generate[5].axes' entries must be \"x\", \"y\" or \"z\""));
  EXPECT_TRUE(has_problem(problems, 21, "'generate[6].axes' must be a non-empty array"));
  EXPECT_TRUE(has_problem(problems, 22, "'generate[6].step' must be a number"));
  EXPECT_TRUE(has_problem(problems, 23, "unknown key 'generate[6].prefix'"));
}

const std::string kScanPhase =
    "name = \"t\"\n[[phase]]\nname = \"scan\"\nfixture = { carrier = false }\n";  // 4 lines

PlanOutcome check_scan(const std::string& text) {
  return check_plan(parse_procedure(text, "test.toml"), default_profile());
}

TEST(PlanPlaneScan, ShortestTimeOrderingIsRefused) {
  const PlanOutcome o = check_scan(
      "name = \"t\"\nordering = \"shortest-time\"\n"
      "[[phase]]\nname = \"scan\"\n"
      "[[generate]]\nkind = \"plane-scan\"\n"  // 5, 6
      "[fit]\nmodel = \"orthogonality\"\n");
  EXPECT_FALSE(o.plan.has_value());
  EXPECT_TRUE(has_problem(o.errors, 2,
                          "ordering = \"shortest-time\" would reorder the plane scan of line 5"));
}

TEST(PlanPlaneScan, OrthogonalityNeedsAScanAboutEveryAxis) {
  const PlanOutcome none = check_scan(kScanPhase +
                                      "[[attitude]]\nlabel = \"a\"\nphi = 0\ngamma = 0\ntheta = 0\n"
                                      "[fit]\nmodel = \"orthogonality\"\n");  // 10, 11
  EXPECT_TRUE(has_problem(none.errors, 11,
                          "the orthogonality model needs a plane scan about each sensor axis (x, y "
                          "and z) in the fit set; there is none about x, y, z"));
  const PlanOutcome two = check_scan(kScanPhase +
                                     "[[generate]]\nkind = \"plane-scan\"\naxes = [\"x\", \"y\"]\n"
                                     "[fit]\nmodel = \"orthogonality\"\n");  // 8, 9
  EXPECT_TRUE(has_problem(two.errors, 9, "there is none about z"));
  EXPECT_EQ(two.errors.size(), 1u);
}

TEST(PlanPlaneScan, OrthogonalityNeedsEightDistinctAnglesPerScan) {
  const PlanOutcome coarse =
      check_scan(kScanPhase + "[[generate]]\nkind = \"plane-scan\"\nstep = 60\n" +
                 "[fit]\nmodel = \"orthogonality\"\n");  // 8, 9
  ASSERT_EQ(coarse.errors.size(), 3u);
  EXPECT_TRUE(has_problem(coarse.errors, 9,
                          "the orthogonality model needs at least 8 distinct angles in each "
                          "plane scan; the plane scan about x has 6"));
  const PlanOutcome enough =
      check_scan(kScanPhase + "[[generate]]\nkind = \"plane-scan\"\nstep = 45\n" +
                 "[fit]\nmodel = \"orthogonality\"\n");
  EXPECT_TRUE(enough.errors.empty()) << enough.errors.front().to_string();
  EXPECT_TRUE(enough.warnings.empty()) << enough.warnings.front().to_string();
  EXPECT_EQ(enough.plan->design.required_fit, 24);
  EXPECT_EQ(enough.plan->design.fit_attitudes, 3 * 17);
  EXPECT_EQ(enough.plan->design.distinct_fit, 3 * 8);
  EXPECT_NEAR(enough.plan->design.condition_number, 1.0, 1e-9);  // a uniform scan
}

TEST(PlanPlaneScan, FieldAlongAScanAxisWarns) {
  // A vertical field lies along the heading axis, which every scan of the default rig turns.
  const PlanOutcome o =
      check_scan(kScanPhase + "[[generate]]\nkind = \"plane-scan\"\n" +
                 "[fit]\nmodel = \"orthogonality\"\n[lab_field]\ninclination_deg = 88\n");
  EXPECT_TRUE(o.errors.empty()) << o.errors.front().to_string();
  ASSERT_EQ(o.warnings.size(), 3u);
  EXPECT_TRUE(has_problem(o.warnings, 5,
                          "the plane scan about x turns the sensor about a direction only 2 "
                          "degrees from the lab field"));
}

TEST(PlanPlaneScan, AffineModelOnAPlaneScanWarns) {
  const PlanOutcome o = check_scan(kScanPhase + "[[generate]]\nkind = \"plane-scan\"\n");
  EXPECT_TRUE(o.errors.empty()) << o.errors.front().to_string();
  EXPECT_TRUE(has_problem(o.warnings, 5, "a plane scan is for [fit] model = \"orthogonality\""));
}

TEST(PlanPlaneScan, GeneratedScanKeepsItsPlaceAmongWrittenAttitudes) {
  const PlanOutcome o = check_scan(kScanPhase +
                                   "[[attitude]]\nlabel = \"a\"\nphi = 10\ngamma = 0\ntheta = 0\n"
                                   "[[generate]]\nkind = \"plane-scan\"\naxes = [\"z\"]\n"
                                   "[[attitude]]\nlabel = \"b\"\nphi = 20\ngamma = 10\ntheta = 0\n"
                                   "[[generate]]\nkind = \"paper\"\n");
  ASSERT_TRUE(o.plan.has_value()) << o.errors.front().to_string();
  const auto& a = o.plan->attitudes;
  ASSERT_EQ(a.size(), 1u + 25 + 1 + 13);
  EXPECT_EQ(a[0].label, "a");
  EXPECT_EQ(a[1].label, "scan-z-f000");
  EXPECT_EQ(a[25].label, "scan-z-b000");
  EXPECT_EQ(a[26].label, "b");
  EXPECT_EQ(a[27].label, "t1");
}

TEST(PlanPlaneScan, ExampleRunsAsWrittenAndTurnsTheWayItIsWritten) {
  const Plan p = plan(testing::example("plane-scan.toml"), default_profile());
  ASSERT_EQ(p.phases.size(), 1u);
  const auto& steps = p.phases[0].steps;
  ASSERT_EQ(steps.size(), 75u);
  EXPECT_EQ(steps[0].target.label, "scan-x-f000");
  EXPECT_EQ(steps[74].target.label, "scan-z-b000");
  // Home -> (0, 0, 90): theta 90 deg at 20 deg/s, 40 deg/s^2: 90 / 20 + 20 / 40 = 5 s.
  EXPECT_NEAR(steps[0].estimate.move_s, 5.0, 1e-12);
  // 330 -> 360 goes on by +30 (30 / 30 + 30 / 60 = 1.5 s) and the return pass comes back.
  EXPECT_DOUBLE_EQ(steps[11].commanded.phi_deg, 330);
  EXPECT_DOUBLE_EQ(steps[12].commanded.phi_deg, 360);
  EXPECT_NEAR(steps[12].estimate.move_s, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(steps[13].commanded.phi_deg, 330);
  EXPECT_DOUBLE_EQ(steps[24].commanded.phi_deg, 0);
  for (std::size_t k = 1; k < steps.size(); ++k) {
    // Consecutive commands of one scan differ by one step of one axis.
    const double d = std::abs(steps[k].commanded.phi_deg - steps[k - 1].commanded.phi_deg);
    if (steps[k].target.label.substr(0, 6) == steps[k - 1].target.label.substr(0, 6)) {
      EXPECT_DOUBLE_EQ(d, 30) << steps[k].target.label;
    }
  }
  EXPECT_NEAR(p.phases[0].total.settle_s, 75 * 0.3, 1e-9);
  EXPECT_NEAR(p.phases[0].total.sample_s, 75 * 0.5, 1e-9);
  EXPECT_GT(p.total.total_s(), 0);
}

TEST(PlanAttitudeModel, OnePhaseSphereIsLikeAffine) {
  const PlanOutcome o = check_plan(testing::example("attitude24.toml"), default_profile());
  ASSERT_TRUE(o.plan.has_value()) << o.errors.front().to_string();
  EXPECT_TRUE(o.warnings.empty()) << o.warnings.front().to_string();
  EXPECT_EQ(o.plan->phases.size(), 1u);
  EXPECT_EQ(o.plan->design.required_fit, 4);
  EXPECT_LT(o.plan->design.condition_number, 1e3);
  // About half of the paired sphere24.toml: the same attitudes, one phase instead of two.
  const Plan paired = plan(testing::example("sphere24.toml"), default_profile());
  EXPECT_NEAR(o.plan->total.total_s() / paired.total.total_s(), 0.5, 0.05);
}

TEST(PlanAttitudeModel, HeadingOnlyAttitudesAreDegenerate) {
  std::string text = kScanPhase;
  for (int k = 0; k < 8; ++k)
    text += "[[attitude]]\nlabel = \"h" + std::to_string(k) +
            "\"\nphi = " + std::to_string(45 * k) + "\ngamma = 0\ntheta = 0\n";
  const PlanOutcome o = check_scan(text + "[fit]\nmodel = \"attitude\"\n");
  ASSERT_EQ(o.errors.size(), 1u);
  EXPECT_NE(o.errors[0].message.find("for the attitude model"), std::string::npos);
  EXPECT_NE(o.errors[0].message.find("is degenerate"), std::string::npos);
}

}  // namespace
}  // namespace rig::procedures

namespace rig::procedures {
namespace {

// The attitude model and compose fit against the lab field in nT: a rig that states none
// is refused before anything moves, unless a session is named to estimate it from.
TEST(PlanAttitudeModel, NeedsALabFieldFromTheProfileOrASession) {
  drivers::RigProfile no_site = default_profile();
  no_site.site.reset();
  const PlanOutcome refused = check_plan(testing::example("attitude24.toml"), no_site);
  ASSERT_EQ(refused.errors.size(), 1u);
  EXPECT_NE(refused.errors[0].message.find("states none"), std::string::npos)
      << refused.errors[0].message;
  EXPECT_GT(refused.errors[0].line, 0);
  const PlanOutcome paper = check_plan(testing::example("paper.toml"), no_site);
  ASSERT_EQ(paper.errors.size(), 1u);
  EXPECT_EQ(paper.errors[0].message.rfind("compose fits against the lab field", 0), 0u);

  Procedure estimated = testing::example("attitude24.toml");
  estimated.fit_sources.lab_field_from = 1;
  EXPECT_TRUE(check_plan(estimated, no_site).errors.empty());
  EXPECT_TRUE(check_plan(testing::example("attitude24.toml"), default_profile()).errors.empty());
}

}  // namespace
}  // namespace rig::procedures
