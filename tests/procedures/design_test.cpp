// rig design's search (procedures design.h) on the shipped profiles: the designs meet their
// targets in the planner's own prediction, stay inside every limit, validate against the other
// shipped profile, and reach issue 27's goals against sphere24 and a 60-direction sphere.
#include "rig/procedures/design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "procedure_test_util.h"
#include "rig/procedures/plan.h"

namespace rig::procedures {
namespace {

using testing::default_profile;

const drivers::RigProfile& plc_profile() {
  static const drivers::RigProfile profile = drivers::load_profile(RIG_PLC_PROFILE);
  return profile;
}

struct Worst {
  double offset_nT = 0, matrix_ppm = 0;
};
Worst worst(const Plan& plan) {
  Worst w;
  for (const solver::Parameter& q : plan.design.prediction.value().parameters) {
    if (q.name.front() == 'b')
      w.offset_nT = std::max(w.offset_nT, q.std_error);
    else
      w.matrix_ppm = std::max(w.matrix_ppm, q.std_error * 1e6);
  }
  return w;
}

DesignRequest request(solver::Model model, DesignTarget target, int test = 2) {
  DesignRequest r;
  r.model = model;
  r.target = target;
  r.test_attitudes = test;
  return r;
}

void expect_inside_limits(const Procedure& p, const drivers::RigProfile& profile) {
  for (const PlannedAttitude& a : p.attitudes)
    for (std::size_t axis = 0; axis < 3; ++axis)
      EXPECT_TRUE(profile.turntable.limits[axis].allows(a.attitude[axis]))
          << a.label << " axis " << axis << " = " << a.attitude[axis];
}

int count(const Procedure& p, solver::ReadingSet set) {
  return static_cast<int>(std::count_if(p.attitudes.begin(), p.attitudes.end(),
                                        [&](const PlannedAttitude& a) { return a.set == set; }));
}

// The design meets the shipped procedure's own predicted errors in at most half its time.
void expect_meets_in_half_the_time(const Design& d, const Plan& shipped) {
  const Worst target = worst(shipped), got = worst(d.plan);
  EXPECT_LE(got.offset_nT, target.offset_nT);
  EXPECT_LE(got.matrix_ppm, target.matrix_ppm);
  EXPECT_LE(d.plan.total.total_s(), 0.5 * shipped.total.total_s());
}

// Issue 27's first goal: sphere24's own predicted standard errors in at most half its rig time.
TEST(Design, AffineReachesSphere24sUncertaintyInHalfItsTime) {
  const Plan sphere = plan(testing::example("sphere24.toml"), default_profile());
  const Worst target = worst(sphere);
  const Design d = design_procedure(
      request(solver::Model::kAffine, {target.offset_nT, target.matrix_ppm, std::nullopt}),
      default_profile());
  expect_meets_in_half_the_time(d, sphere);
  EXPECT_GE(count(d.procedure, solver::ReadingSet::kFit), 4 + 4);  // redundancy
  EXPECT_EQ(count(d.procedure, solver::ReadingSet::kTest), 2);
  ASSERT_EQ(d.plan.phases.size(), 2u);  // paired: reference, then carrier
  expect_inside_limits(d.procedure, default_profile());
  expect_inside_limits(d.procedure, plc_profile());
  const PlanOutcome on_plc = check_plan(d.procedure, plc_profile());
  EXPECT_TRUE(on_plc.errors.empty()) << on_plc.errors.front().to_string();
}

// The second goal: the scalar model against a 60-direction sphere, the same.
TEST(Design, ScalarReachesA60DirectionSpheresUncertaintyInHalfItsTime) {
  const std::string sphere60 = R"(name = "sphere60"
ordering = "shortest-time"
[[phase]]
name = "reference"
fixture = { carrier = false }
[[phase]]
name = "carrier"
fixture = { carrier = true }
[sampling]
samples = 10
rate_hz = 10.0
settle_s = 0.5
[[generate]]
kind = "sphere"
count = 60
[holdout]
random = 6
seed = 24
[fit]
model = "scalar"
)";
  const Plan sphere = plan(parse_procedure(sphere60, "sphere60.toml"), default_profile());
  const Worst target = worst(sphere);
  const Design d = design_procedure(
      request(solver::Model::kScalar, {target.offset_nT, target.matrix_ppm, std::nullopt}),
      default_profile());
  expect_meets_in_half_the_time(d, sphere);
  EXPECT_GE(count(d.procedure, solver::ReadingSet::kFit), 9 + 4);
  expect_inside_limits(d.procedure, default_profile());
}

// Within minutes: the time is kept, and more minutes buy a smaller uncertainty.
TEST(Design, WithinMinutesKeepsTheTimeAndMoreTimeHelps) {
  const Design one = design_procedure(
      request(solver::Model::kAttitude, {std::nullopt, std::nullopt, 1.0}), default_profile());
  const Design two = design_procedure(
      request(solver::Model::kAttitude, {std::nullopt, std::nullopt, 2.0}), default_profile());
  EXPECT_LE(one.plan.total.total_s(), 60.0);
  EXPECT_LE(two.plan.total.total_s(), 120.0);
  EXPECT_EQ(one.plan.phases.size(), 1u);  // the attitude model: one phase against the field
  EXPECT_LT(worst(two.plan).offset_nT, worst(one.plan).offset_nT);
  EXPECT_LT(worst(two.plan).matrix_ppm, worst(one.plan).matrix_ppm);
}

// A rig with narrower tilts: every attitude stays inside them, and the target is still met.
TEST(Design, StaysInsideNarrowLimits) {
  drivers::RigProfile narrow = default_profile();
  narrow.turntable.limits[1].min_deg = -40;
  narrow.turntable.limits[1].max_deg = 30;
  narrow.turntable.limits[2].min_deg = -50;
  narrow.turntable.limits[2].max_deg = 60;
  const Design d =
      design_procedure(request(solver::Model::kAffine, {1.0, 40.0, std::nullopt}), narrow);
  expect_inside_limits(d.procedure, narrow);
  EXPECT_LE(worst(d.plan).offset_nT, 1.0);
  EXPECT_LE(worst(d.plan).matrix_ppm, 40.0);
}

TEST(Design, RefusesWhatItCannotServe) {
  // Beyond what the samples allowed and the sizes tried can reach.
  EXPECT_THROW(
      design_procedure(request(solver::Model::kAffine, {0.001, std::nullopt, std::nullopt}),
                       default_profile()),
      std::invalid_argument);
  // No time for even the moves.
  EXPECT_THROW(design_procedure(request(solver::Model::kAffine, {std::nullopt, std::nullopt, 0.1}),
                                default_profile()),
               std::invalid_argument);
  // No noise model to predict from.
  EXPECT_THROW(design_procedure(request(solver::Model::kAffine, {1.0, std::nullopt, std::nullopt}),
                                plc_profile()),
               std::invalid_argument);
  EXPECT_THROW(
      design_procedure(request(solver::Model::kOrthogonality, {1.0, std::nullopt, std::nullopt}),
                       default_profile()),
      std::invalid_argument);
}

}  // namespace
}  // namespace rig::procedures
