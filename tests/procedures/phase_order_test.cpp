// `order = "per-attitude"` (issue 27): parsed, checked against the rig's fixture, planned as one
// tour with the fixture's switch time counted; and `rig design` choosing it only where faster.
#include <gtest/gtest.h>

#include "procedure_test_util.h"
#include "rig/procedures/design.h"
#include "rig/procedures/plan.h"
#include "rig/procedures/run_engine.h"

namespace rig::procedures {
namespace {

using testing::default_profile;
using testing::has_problem;

// The shipped profile with a fixture that switches in `switch_s` seconds.
drivers::RigProfile switching_profile(double switch_s = 2.0) {
  drivers::RigProfile p = default_profile();
  p.fixture.switch_s = switch_s;
  return p;
}

const std::string kPaired =
    "name = \"t\"\n"                   // 1
    "order = \"per-attitude\"\n"       // 2
    "[[phase]]\n"                      // 3
    "name = \"reference\"\n"           // 4
    "fixture = { carrier = false }\n"  // 5
    "[[phase]]\n"                      // 6
    "name = \"carrier\"\n"             // 7
    "fixture = { carrier = true }\n"   // 8
    "[sampling]\nsamples = 5\nsettle_s = 0.5\n"
    "[[attitude]]\nlabel = \"a\"\nphi = 0\ngamma = 0\ntheta = 0\n"
    "[[attitude]]\nlabel = \"b\"\nphi = 90\ngamma = 30\ntheta = 0\n"
    "[[attitude]]\nlabel = \"c\"\nphi = 180\ngamma = 0\ntheta = 45\n"
    "[[attitude]]\nlabel = \"d\"\nphi = 270\ngamma = -45\ntheta = 90\n"
    "[[attitude]]\nlabel = \"e\"\nphi = 45\ngamma = 60\ntheta = -30\n";

std::string by_phase(std::string text) {
  return text.replace(text.find("per-attitude"), 12, "by-phase");
}

TEST(PhaseOrder, UnknownOrderIsAnErrorAtItsLine) {
  std::string text = kPaired;
  text.replace(text.find("per-attitude"), 12, "interleaved");
  EXPECT_TRUE(has_problem(testing::parse_problems(text), 2, "\"by-phase\" or \"per-attitude\""));
  EXPECT_EQ(parse_procedure(by_phase(kPaired), "test.toml").phase_order, PhaseOrder::kByPhase);
  EXPECT_EQ(parse_procedure(kPaired, "test.toml").phase_order, PhaseOrder::kPerAttitude);
}

TEST(PhaseOrder, PerAttitudeNeedsAFixtureThatSwitchesInSecondsAndNoPrompt) {
  const Procedure p = parse_procedure(kPaired, "test.toml");
  const PlanOutcome manual = check_plan(p, default_profile());
  EXPECT_TRUE(has_problem(manual.errors, 2, "states no [fixture] switch_s"))
      << manual.errors.size();
  EXPECT_TRUE(check_plan(p, switching_profile()).errors.empty());

  std::string prompted = kPaired;
  const std::string header = "[[phase]]\nname = \"carrier\"\n";
  prompted.insert(prompted.find(header) + header.size(), "prompt = \"Slide the carrier in.\"\n");
  const PlanOutcome asked = check_plan(parse_procedure(prompted, "test.toml"), switching_profile());
  EXPECT_TRUE(has_problem(asked.errors, 6, "at every attitude"));
}

TEST(PhaseOrder, OneTourWithASwitchWaitAtEachPhase) {
  const Plan one = plan(parse_procedure(kPaired, "test.toml"), switching_profile(2.0));
  const Plan two = plan(parse_procedure(by_phase(kPaired), "test.toml"), switching_profile(2.0));
  ASSERT_EQ(one.phases.size(), 2u);
  EXPECT_EQ(one.phase_order, PhaseOrder::kPerAttitude);
  const PhasePlan& reference = one.phases[0];
  const PhasePlan& carrier = one.phases[1];
  ASSERT_EQ(carrier.steps.size(), reference.steps.size());
  for (std::size_t i = 0; i < carrier.steps.size(); ++i) {
    EXPECT_EQ(carrier.steps[i].target.label, reference.steps[i].target.label);
    EXPECT_EQ(carrier.steps[i].estimate.move_s, 0.0);
    // The carrier slides in at the attitude just reached: 2 s, the 0.5 s dwell overlapping it.
    EXPECT_DOUBLE_EQ(carrier.steps[i].estimate.switch_s, 1.5);
    // And out again while the table moves to the next: only what the move does not cover.
    const TimeEstimate& r = reference.steps[i].estimate;
    EXPECT_DOUBLE_EQ(r.switch_s, std::max(0.0, 2.0 - r.move_s - r.settle_s));
  }
  // Moves once: the one tour's moves are the first tour's of the two-tour order.
  EXPECT_NEAR(one.total.move_s, two.phases[0].total.move_s, 1e-9);
  EXPECT_LT(one.total.move_s, two.total.move_s);
  EXPECT_NEAR(one.total.total_s(), one.phases[0].total.total_s() + carrier.total.total_s(), 1e-9);
  // Two tours switch once, before the carrier's tour.
  const TimeEstimate& first = two.phases[1].steps[0].estimate;
  EXPECT_DOUBLE_EQ(first.switch_s, std::max(0.0, 2.0 - first.move_s - first.settle_s));
  EXPECT_DOUBLE_EQ(two.phases[1].total.switch_s, first.switch_s);
  EXPECT_DOUBLE_EQ(two.phases[1].steps[1].estimate.switch_s, 0.0);
}

TEST(PhaseOrder, RunPhasesInterleaveThePhasesAtEachAttitude) {
  const Plan one = plan(parse_procedure(kPaired, "test.toml"), switching_profile());
  const std::vector<RunPhase> phases = run_phases(one);
  ASSERT_EQ(phases.size(), 10u);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    ASSERT_EQ(phases[i].attitudes.size(), 1u);
    EXPECT_EQ(phases[i].phase.name, i % 2 ? "carrier" : "reference");
    EXPECT_EQ(phases[i].attitudes[0].label, one.phases[0].steps[i / 2].target.label);
  }
}

DesignRequest affine_request() {
  DesignRequest r;
  r.model = solver::Model::kAffine;
  r.target = {0.532, 15.994, std::nullopt};
  return r;
}

TEST(PhaseOrder, DesignTakesOneTourWhereTheFixtureSwitchesFastAndSaysWhy) {
  const Design fast = design_procedure(affine_request(), switching_profile(2.0));
  EXPECT_EQ(fast.procedure.phase_order, PhaseOrder::kPerAttitude);
  EXPECT_EQ(fast.plan.phase_order, PhaseOrder::kPerAttitude);
  EXPECT_NE(fast.order_reason.find("per-attitude (one tour): faster"), std::string::npos)
      << fast.order_reason;
  Procedure two_tours = fast.procedure;
  two_tours.phase_order = PhaseOrder::kByPhase;
  EXPECT_LT(fast.plan.total.total_s(), plan(two_tours, switching_profile(2.0)).total.total_s());

  const Design manual = design_procedure(affine_request(), default_profile());
  EXPECT_EQ(manual.procedure.phase_order, PhaseOrder::kByPhase);
  EXPECT_NE(manual.order_reason.find("states no [fixture] switch_s"), std::string::npos)
      << manual.order_reason;

  // A slide slower than the moves it would save: two tours.
  const Design slow = design_procedure(affine_request(), switching_profile(60.0));
  EXPECT_EQ(slow.procedure.phase_order, PhaseOrder::kByPhase);
  EXPECT_NE(slow.order_reason.find("not slower than one tour"), std::string::npos)
      << slow.order_reason;
}

}  // namespace
}  // namespace rig::procedures
