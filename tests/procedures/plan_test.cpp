// Planning: estimates, phases, and every validation error against a rig profile.
#include "rig/procedures/plan.h"

#include <gtest/gtest.h>

#include <tuple>

#include "procedure_test_util.h"
#include "rig/drivers/kinematics.h"

namespace rig::procedures {
namespace {

using testing::default_profile;
using testing::has_problem;

PlanOutcome check(const std::string& text) {
  return check_plan(parse_procedure(text, "test.toml"), default_profile());
}

std::string attitude(const std::string& label, double phi, double gamma, double theta,
                     const char* set = "fit") {
  return "[[attitude]]\nlabel = \"" + label + "\"\nphi = " + std::to_string(phi) +
         "\ngamma = " + std::to_string(gamma) + "\ntheta = " + std::to_string(theta) +
         "\nset = \"" + set + "\"\n";  // 6 lines
}

const std::string kTwoPhases =
    "name = \"t\"\n[[phase]]\nname = \"reference\"\n[[phase]]\nname = \"carrier\"\n"
    "fixture = { carrier = true }\n";  // 6 lines

TEST(Plan, ExamplesValidateAgainstTheDefaultProfile) {
  for (const char* name :
       {"paper.toml", "sphere24.toml", "quick6.toml", "plane-scan.toml", "attitude24.toml"}) {
    const PlanOutcome outcome = check_plan(testing::example(name), default_profile());
    EXPECT_TRUE(outcome.errors.empty()) << name << ": " << outcome.errors.front().to_string();
    EXPECT_TRUE(outcome.warnings.empty()) << name << ": " << outcome.warnings.front().to_string();
    ASSERT_TRUE(outcome.plan.has_value()) << name;
    EXPECT_GT(outcome.plan->total.total_s(), 0) << name;
  }
}

// Issue 27: the design's prediction is the solver's for the fields its attitudes show through
// the profile's chain and [site], its samples and the profile's noise; paired for the affine
// and the scalar model (the reference phase is a reading too: a run's scalar fit takes |Fr| of
// it, and bench/design_monte_carlo.py's 50 runs found the one-sided prediction 1.4-1.7x short),
// one-sided for the attitude model.
TEST(Plan, TheDesignPredictsItsStandardErrorsFromTheProfilesNoise) {
  const drivers::RigProfile& profile = default_profile();
  for (const auto& [name, model, paired] :
       {std::tuple{"sphere24.toml", solver::Model::kAffine, true},
        {"sphere24.toml", solver::Model::kScalar, true},
        {"attitude24.toml", solver::Model::kAttitude, false}}) {
    Procedure procedure = testing::example(name);
    procedure.fit.model = model;
    const Plan p = plan(procedure, profile);
    ASSERT_TRUE(p.design.prediction) << name;
    std::vector<solver::DesignPoint> points;
    for (const PlannedAttitude& a : p.attitudes)
      points.push_back({drivers::attitude_rotation(profile.kinematics, a.attitude).transpose() *
                            profile.site->lab_field_nT,
                        a.set, procedure.sampling.samples_per_attitude});
    const solver::Prediction expected = solver::predict_uncertainty(
        procedure.fit.model, points,
        {{*profile.magnetometer.noise_nT, profile.magnetometer.averaging_floor_nT}, paired});
    ASSERT_EQ(p.design.prediction->parameters.size(), expected.parameters.size()) << name;
    for (std::size_t k = 0; k < expected.parameters.size(); ++k)
      EXPECT_DOUBLE_EQ(p.design.prediction->parameters[k].std_error,
                       expected.parameters[k].std_error)
          << name << " " << expected.parameters[k].name;
    EXPECT_NE(p.design.prediction_basis.find(paired ? "paired" : "one phase"), std::string::npos)
        << p.design.prediction_basis;
  }
}

TEST(Plan, NoNoiseModelNoPrediction) {
  drivers::RigProfile profile = default_profile();
  profile.magnetometer.noise_nT.reset();
  EXPECT_FALSE(plan(testing::example("sphere24.toml"), profile).design.prediction);
  EXPECT_FALSE(plan(testing::example("plane-scan.toml"), default_profile()).design.prediction);
}

TEST(Plan, PaperPlanVisitsTheAttitudesAsWrittenWithEstimates) {
  const Plan p = plan(testing::example("paper.toml"), default_profile());
  ASSERT_EQ(p.phases.size(), 2u);
  const PhasePlan& reference = p.phases[0];
  ASSERT_EQ(reference.steps.size(), 13u);
  EXPECT_EQ(reference.steps[0].target.label, "t1");
  EXPECT_EQ(reference.steps[12].target.label, "v5");
  EXPECT_EQ(reference.steps[0].estimate.move_s, 0.0);  // t1 is the home attitude
  // t1 -> t2: phi 45 deg (45/30 + 0.5 = 2 s), gamma 12, theta 16 (16/20 + 0.5 = 1.3 s).
  EXPECT_NEAR(reference.steps[1].estimate.move_s, 2.0, 1e-12);
  EXPECT_NEAR(reference.total.settle_s, 13 * 0.5, 1e-12);
  EXPECT_NEAR(reference.total.sample_s, 13 * 1.0, 1e-12);
  EXPECT_NEAR(reference.total.move_s, reference.as_written_move_s, 1e-12);
  // The carrier phase starts where the reference ended: at v5, heading 288 after 1.8 turns.
  EXPECT_DOUBLE_EQ(p.phases[1].start.phi_deg, 288 + 360);
  EXPECT_NEAR(p.total.total_s(), reference.total.total_s() + p.phases[1].total.total_s(), 1e-9);
  EXPECT_EQ(p.design.fit_attitudes, 8);
  EXPECT_EQ(p.design.test_attitudes, 5);
  EXPECT_GT(p.design.condition_number, 1.0);
  EXPECT_LT(p.design.condition_number, 1e3);
}

TEST(Plan, CommandedHeadingTakesTheShortWay) {
  const Plan p = plan(testing::example("paper.toml"), default_profile());
  // t8 (315) -> v1 (0): +45, commanded 360; v1 .. v5 go on upwards to 648 (288). Then the carrier
  // phase's t1 (0) is +72 further: 720, not back by 288.
  EXPECT_DOUBLE_EQ(p.phases[0].steps[8].commanded.phi_deg, 360);
  EXPECT_DOUBLE_EQ(p.phases[1].steps[0].commanded.phi_deg, 720);
  EXPECT_EQ(p.phases[1].steps[0].target.attitude.phi_deg, 0);
}

TEST(Plan, AttitudeOutsideTheLimitsNamesLabelAxisAndLimit) {
  const PlanOutcome o = check(kTwoPhases + attitude("a", 0, 95, 0) + attitude("b", 10, 0, -91.5) +
                              attitude("c", 720, 10, 10) + attitude("d", 0, 20, 20));
  ASSERT_EQ(o.errors.size(), 2u);
  EXPECT_TRUE(has_problem(
      o.errors, 7, "attitude 'a': gamma = 95 is outside the limits of rig 'rig-sim' (-90 .. 90)"));
  EXPECT_TRUE(has_problem(o.errors, 13, "attitude 'b': theta = -91.5 is outside the limits"));
  EXPECT_FALSE(o.plan.has_value());
}

TEST(Plan, GeneratedAttitudeOutsideTheLimitsIsReportedAtItsGenerator) {
  const PlanOutcome o = check(kTwoPhases +
                              "[[generate]]\nkind = \"grid\"\n"
                              "phi = { from = 0, to = 270, step = 90 }\n"
                              "gamma = { from = 0, to = 100, step = 50 }\ntheta = 10\n");
  ASSERT_EQ(o.errors.size(), 4u);  // the four attitudes at gamma = 100
  EXPECT_TRUE(has_problem(o.errors, 7, "attitude 'g03': gamma = 100 is outside the limits"));
}

TEST(Plan, UnknownFixtureOutputIsAnError) {
  const PlanOutcome o = check("name = \"t\"\n[[phase]]\nname = \"r\"\nfixture = { coil = true }\n" +
                              attitude("a", 0, 0, 0));
  EXPECT_TRUE(has_problem(
      o.errors, 2, "phase 'r': fixture output 'coil' is not in rig 'rig-sim' (it has: carrier)"));
}

TEST(Plan, TooFewDistinctFitAttitudesForTheModel) {
  // Four fit attitudes, but two are the same rotation (heading 0 and 360): 3 distinct.
  const PlanOutcome affine = check(
      kTwoPhases + attitude("a", 0, 10, 0) + attitude("b", 360, 10, 0) + attitude("c", 90, 0, 30) +
      attitude("d", 0, 0, 0) + attitude("e", 45, 45, 45, "test") + "[fit]\nmodel = \"affine\"\n");
  EXPECT_TRUE(
      has_problem(affine.errors, 38,
                  "the affine model needs at least 4 distinct fit attitudes, the procedure has 3 "
                  "(4 in the fit set)"));
  std::string eight = kTwoPhases;
  for (int k = 0; k < 8; ++k)
    eight += attitude("a" + std::to_string(k), 45.0 * k, 10.0 * k - 40, 0);
  const PlanOutcome scalar = check(eight + "[fit]\nmodel = \"scalar\"\n");
  EXPECT_TRUE(
      has_problem(scalar.errors, 56, "the scalar model needs at least 9 distinct fit attitudes"));
}

TEST(Plan, HeadingOnlyAttitudesCannotDetermineTheAffineModel) {
  // Turning about the vertical alone keeps the field's component along it constant: the
  // design's F_z column is a multiple of its constant column.
  std::string text = kTwoPhases;
  for (int k = 0; k < 8; ++k) text += attitude("h" + std::to_string(k), 45.0 * k, 0, 0);
  const PlanOutcome o = check(text);
  ASSERT_EQ(o.errors.size(), 1u);
  EXPECT_NE(o.errors[0].message.find("is degenerate"), std::string::npos)
      << o.errors[0].to_string();
}

TEST(Plan, NearlyDegenerateAttitudesWarn) {
  std::string text = kTwoPhases;
  for (int k = 0; k < 8; ++k)
    text += attitude("h" + std::to_string(k), 45.0 * k, k == 0 ? 0.1 : 0, 0);
  const PlanOutcome o = check(text);
  EXPECT_TRUE(o.errors.empty()) << o.errors.front().to_string();
  ASSERT_EQ(o.warnings.size(), 1u);
  EXPECT_NE(o.warnings[0].message.find("poorly conditioned"), std::string::npos);
  EXPECT_GT(o.plan->design.condition_number, 1e3);
}

TEST(Plan, SphereLabelsCollidingWithWrittenOnesAreDuplicates) {
  const PlanOutcome o = check(kTwoPhases + attitude("s03", 0, 0, 0) +
                              "[[generate]]\nkind = \"sphere\"\ncount = 10\n");
  EXPECT_TRUE(has_problem(o.errors, 13, "duplicate label 's03' (first at line 7)"));
}

TEST(Plan, HoldoutLargerThanTheFitSetIsAnError) {
  const PlanOutcome o =
      check(kTwoPhases + "[[generate]]\nkind = \"sphere\"\ncount = 8\n[holdout]\nrandom = 9\n");
  EXPECT_TRUE(has_problem(o.errors, 10, "holdout of 9 attitudes, but there are 8 fit attitudes"));
}

TEST(Plan, EveryErrorIsReportedAtOnce) {
  const Procedure p =
      parse_procedure("name = \"t\"\n[[phase]]\nname = \"r\"\nfixture = { coil = true }\n" +
                          attitude("a", 0, 95, 0) + attitude("b", 0, 0, 100),
                      "test.toml");
  try {
    plan(p, default_profile());
    FAIL() << "no error";
  } catch (const ProcedureError& e) {
    EXPECT_EQ(e.problems().size(), 4u) << e.what();  // 2 limits, 1 fixture, too few attitudes
    EXPECT_NE(std::string(e.what()).find("test.toml:5: attitude 'a': gamma = 95"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("test.toml:11: attitude 'b': theta = 100"),
              std::string::npos);
  }
}

TEST(Plan, Sphere24HoldoutIsTheSameEveryTime) {
  const Plan a = plan(testing::example("sphere24.toml"), default_profile());
  const Plan b = plan(testing::example("sphere24.toml"), default_profile());
  ASSERT_EQ(a.attitudes.size(), 24u);
  int test = 0;
  for (std::size_t k = 0; k < 24; ++k) {
    EXPECT_EQ(a.attitudes[k].set, b.attitudes[k].set);
    test += a.attitudes[k].set == solver::ReadingSet::kTest;
  }
  EXPECT_EQ(test, 6);
  EXPECT_EQ(a.design.fit_attitudes, 18);
}

TEST(Plan, LongMovesBeyondTheSettleTimeoutWarn) {
  const PlanOutcome o = check(kTwoPhases + "[sampling]\nsettle_s = 0.5\nsettle_timeout_s = 2\n" +
                              "[[generate]]\nkind = \"paper\"\n");
  ASSERT_FALSE(o.warnings.empty());
  EXPECT_TRUE(has_problem(o.warnings, 9, "more than settle_timeout_s = 2"));
}

TEST(FormatDuration, ReadsAsAPersonWouldSayIt) {
  EXPECT_EQ(format_duration(12.34), "12.3 s");
  EXPECT_EQ(format_duration(200), "3 min 20 s");
  EXPECT_EQ(format_duration(3725), "1 h 02 min 05 s");
}

}  // namespace
}  // namespace rig::procedures
