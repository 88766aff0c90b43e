// `[drift] revisit_every` (issue 28, item 3): the planner's revisits of one attitude, their
// labels, the time they add, and the procedure's errors with file:line.
#include "rig/procedures/revisits.h"

#include <gtest/gtest.h>

#include "procedure_test_util.h"
#include "rig/procedures/plan.h"

namespace rig::procedures {
namespace {

using testing::default_profile;
using testing::has_problem;
using testing::kHeader;
using testing::parse_problems;

std::string attitudes(int n) {
  std::string out;
  for (int i = 1; i <= n; ++i)
    out += "[[attitude]]\nlabel = \"a" + std::to_string(i) + "\"\nphi = " + std::to_string(40 * i) +
           "\ngamma = " + std::to_string(20 * (i % 3) - 20) +
           "\ntheta = " + std::to_string(35 * i - 90) + "\n";
  return out;
}

std::vector<std::string> labels(const PhasePlan& phase) {
  std::vector<std::string> out;
  for (const PlanStep& s : phase.steps) out.push_back(s.target.label);
  return out;
}

TEST(Revisits, TheFirstAttitudeIsRevisitedEveryNStepsAndAtTheEnd) {
  const Procedure p =
      parse_procedure(kHeader + attitudes(5) + "[drift]\nrevisit_every = 2\n", "test.toml");
  const Plan plan = procedures::plan(p, default_profile());
  EXPECT_EQ(labels(plan.phases.at(0)),
            (std::vector<std::string>{"a1", "a2", "a1~revisit1", "a3", "a4", "a1~revisit2", "a5",
                                      "a1~revisit3"}));
  // A revisit is the same attitude, commanded again.
  EXPECT_EQ(plan.phases[0].steps[2].target.attitude.phi_deg, 40.0);
  ASSERT_TRUE(plan.revisits);
  EXPECT_EQ(plan.revisits->label, "a1");
  EXPECT_EQ(plan.revisits->visits, 3);
  // Their time is in the plan's: the same procedure without them is shorter by as much.
  const Plan without =
      procedures::plan(parse_procedure(kHeader + attitudes(5), "test.toml"), default_profile());
  EXPECT_FALSE(without.revisits);
  EXPECT_GT(plan.revisits->time.total_s(), 0.0);
  EXPECT_GT(plan.total.total_s(), without.total.total_s() + plan.revisits->time.sample_s);
  // The attitudes the model sees are unchanged.
  EXPECT_EQ(plan.attitudes.size(), 5u);
  EXPECT_EQ(plan.design.fit_attitudes, without.design.fit_attitudes);
}

TEST(Revisits, ANamedAttitudeIsVisitedBeforeTheFirstStepToo) {
  const Procedure p = parse_procedure(
      kHeader + attitudes(4) + "[drift]\nrevisit_every = 4\nrevisit = \"a3\"\n", "test.toml");
  const Plan plan = procedures::plan(p, default_profile());
  EXPECT_EQ(labels(plan.phases.at(0)),
            (std::vector<std::string>{"a3~revisit1", "a1", "a2", "a3", "a4", "a3~revisit2"}));
}

TEST(Revisits, LabelsAreReadBackWithATemperaturePointsSuffix) {
  EXPECT_EQ(revisit_label("s01", 3), "s01~revisit3");
  const auto r = parse_revisit_label("s01~revisit3@20C");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->of, "s01@20C");
  EXPECT_EQ(r->k, 3);
  EXPECT_EQ(parse_revisit_label("s01~revisit12")->of, "s01");
  EXPECT_FALSE(parse_revisit_label("s01"));
  EXPECT_FALSE(parse_revisit_label("s01~revisit"));
  EXPECT_FALSE(parse_revisit_label("s01~revisit0"));
  EXPECT_FALSE(parse_revisit_label("s01~revisit2b"));
  EXPECT_FALSE(parse_revisit_label("~revisit2"));
}

TEST(Revisits, BadDriftTablesAreErrorsWithTheirLine) {
  // Lines 4-8 are a1's attitude; [drift] is line 9.
  auto problems = parse_problems(kHeader + attitudes(1) + "[drift]\nrevisit_every = 0\n");
  EXPECT_TRUE(has_problem(problems, 10, "'drift.revisit_every' must be a whole number"));
  problems = parse_problems(kHeader + attitudes(1) + "[drift]\nrevisit = \"a1\"\n");
  EXPECT_TRUE(has_problem(problems, 9, "revisit_every"));
  problems = parse_problems(kHeader + attitudes(1) + "[drift]\nrevisit_every = 2\nevery = 3\n");
  EXPECT_TRUE(has_problem(problems, 11, "every"));

  const auto outcome = check_plan(
      parse_procedure(kHeader + attitudes(2) + "[drift]\nrevisit_every = 2\nrevisit = \"zz\"\n",
                      "test.toml"),
      default_profile());
  EXPECT_TRUE(has_problem(outcome.errors, 16, "names attitude 'zz'"));
}

TEST(Revisits, AProceduresOwnLabelMayNotReadAsARevisit) {
  const std::string text = kHeader +
                           "[[attitude]]\nlabel = \"a~revisit1\"\nphi = 0\ngamma = 0\ntheta = 0\n" +
                           "[drift]\nrevisit_every = 2\n";
  const auto outcome = check_plan(parse_procedure(text, "test.toml"), default_profile());
  EXPECT_TRUE(has_problem(outcome.errors, 4, "may not end in '~revisitN'"));
}

}  // namespace
}  // namespace rig::procedures
