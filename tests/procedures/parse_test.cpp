// Parsing procedure files: the shipped examples, and every error with its file and line.
#include <gtest/gtest.h>

#include <algorithm>

#include "procedure_test_util.h"
#include "rig/procedures/procedure.h"

namespace rig::procedures {
namespace {

using testing::has_problem;
using testing::kHeader;
using testing::parse_problems;

const std::string kAttitude = "[[attitude]]\nlabel = \"a\"\nphi = 0\ngamma = 0\ntheta = 0\n";

TEST(ParseProcedure, PaperExampleHasTwoPhasesAndThePapersAttitudes) {
  const Procedure p = testing::example("paper.toml");
  EXPECT_EQ(p.name, "paper");
  ASSERT_EQ(p.phases.size(), 2u);
  EXPECT_EQ(p.phases[0].name, "reference");
  EXPECT_EQ(p.phases[1].name, "carrier");
  EXPECT_EQ(p.phases[0].fixture_outputs.at("carrier"), false);
  EXPECT_EQ(p.phases[1].fixture_outputs.at("carrier"), true);
  EXPECT_FALSE(p.phases[1].prompt.has_value());
  EXPECT_EQ(p.sampling.samples_per_attitude, 10);
  EXPECT_DOUBLE_EQ(p.sampling.rate_hz, 10.0);
  EXPECT_EQ(p.sampling.settle_time.count(), 500);
  EXPECT_EQ(p.sampling.settle_timeout.count(), 60000);
  EXPECT_EQ(p.sampling.max_stddev_nT, 20.0);
  EXPECT_EQ(p.sampling.retries, 2);
  ASSERT_EQ(p.attitudes.size(), 13u);
  EXPECT_EQ(p.attitudes[1].label, "t2");
  EXPECT_EQ(p.attitudes[1].attitude.phi_deg, 45);
  EXPECT_EQ(p.attitudes[1].attitude.gamma_deg, 12);
  EXPECT_EQ(p.attitudes[1].attitude.theta_deg, 16);
  EXPECT_EQ(p.attitudes[8].label, "v1");
  EXPECT_EQ(p.attitudes[8].set, solver::ReadingSet::kTest);
  EXPECT_EQ(p.attitudes[7].set, solver::ReadingSet::kFit);
  EXPECT_EQ(p.ordering, Ordering::kAsWritten);
  EXPECT_EQ(p.fit.model, solver::Model::kAffine);
  EXPECT_FALSE(p.needs_profile());
  EXPECT_NE(p.text.find("name = \"paper\""), std::string::npos);
}

TEST(ParseProcedure, Sphere24ExampleDefersItsGeneratorToThePlan) {
  const Procedure p = testing::example("sphere24.toml");
  EXPECT_EQ(p.ordering, Ordering::kShortestTime);
  ASSERT_EQ(p.sphere_generators.size(), 1u);
  EXPECT_EQ(p.sphere_generators[0].count, 24);
  EXPECT_TRUE(p.needs_profile());
  ASSERT_TRUE(p.holdout.has_value());
  EXPECT_EQ(p.holdout->count, 6);
  EXPECT_EQ(p.holdout->seed, 24u);
}

TEST(ParseProcedure, Quick6ExampleHasSixAttitudesOneOfThemTest) {
  const Procedure p = testing::example("quick6.toml");
  ASSERT_EQ(p.attitudes.size(), 6u);
  EXPECT_EQ(p.phases.size(), 1u);
  EXPECT_EQ(p.attitudes[5].set, solver::ReadingSet::kTest);
  EXPECT_EQ(p.sampling.samples_per_attitude, 5);
}

TEST(ParseProcedure, AttitudesAndGeneratorsKeepTheOrderWritten) {
  const Procedure p =
      parse_procedure(kHeader +
                          "[[attitude]]\nlabel = \"first\"\nphi = 1\ngamma = 2\ntheta = 3\n"
                          "[[generate]]\nkind = \"grid\"\nphi = { from = 0, to = 90, step = 45 }\n"
                          "gamma = 10\nprefix = \"g\"\nset = \"test\"\n"
                          "[[attitude]]\nlabel = \"last\"\nphi = 4\ngamma = 5\ntheta = 6\n",
                      "test.toml");
  ASSERT_EQ(p.attitudes.size(), 5u);
  EXPECT_EQ(p.attitudes[0].label, "first");
  EXPECT_EQ(p.attitudes[0].line, 4);
  EXPECT_EQ(p.attitudes[1].label, "g1");
  EXPECT_EQ(p.attitudes[3].attitude.phi_deg, 90);
  EXPECT_EQ(p.attitudes[3].attitude.gamma_deg, 10);
  EXPECT_EQ(p.attitudes[3].set, solver::ReadingSet::kTest);
  EXPECT_EQ(p.attitudes[4].label, "last");
  EXPECT_EQ(p.attitudes[4].attitude.theta_deg, 6);
}

TEST(ParseProcedure, SyntaxErrorNamesTheLine) {
  const auto problems = parse_problems("name = \"t\"\n[[phase]\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 2);
  EXPECT_EQ(problems[0].file, "test.toml");
}

// Issue 11: toml++'s own words ("Error while parsing ...") never reach the user.
TEST(ParseProcedure, SyntaxErrorsAreInPlainWordsWithTheirColumn) {
  const auto header = parse_problems("name = \"t\"\n[[phase]\n");
  ASSERT_EQ(header.size(), 1u);
  EXPECT_EQ(header[0].to_string(),
            "test.toml:2: expected ']]' to close the [[array of tables]] header (column 9)");
  const auto value = parse_problems(kHeader + "[sampling]\nsamples = many\n");
  ASSERT_EQ(value.size(), 1u);
  EXPECT_EQ(value[0].to_string(),
            "test.toml:5: 'many' is not a value: text needs quotes (\"many\"); numbers, true and "
            "false do not (column 11)");
  const auto twice = parse_problems(kHeader + "[sampling]\nsamples = 3\nsamples = 4\n");
  ASSERT_EQ(twice.size(), 1u);
  EXPECT_EQ(twice[0].to_string(),
            "test.toml:6: duplicate key 'samples': it is already set above (column 11)");
  for (const auto& d : {header[0], value[0], twice[0]})
    EXPECT_EQ(d.message.find("Error while parsing"), std::string::npos) << d.message;
}

TEST(ParseProcedure, UnknownKeysSuggestTheNearestKnownOne) {
  const auto problems = parse_problems(kHeader + "[sampling]\nsample = 3\nsetle_s = 1\n");
  EXPECT_TRUE(has_problem(problems, 5,
                          "unknown key 'sampling.sample'; did you mean 'sampling.samples'?"));
  EXPECT_TRUE(has_problem(problems, 6,
                          "unknown key 'sampling.setle_s'; did you mean 'sampling.settle_s'?"));
}

TEST(ParseProcedure, UnknownKeysAreErrorsWithTheirLines) {
  const auto problems =
      parse_problems("name = \"t\"\ncolour = 1\n[[phase]]\nname = \"r\"\nfixtur = {}\n" +
                     kAttitude + "sett = \"fit\"\n[sampling]\nsample = 3\n");
  EXPECT_TRUE(has_problem(problems, 2, "unknown key 'colour'"));
  EXPECT_TRUE(has_problem(problems, 5, "unknown key 'phase[1].fixtur'"));
  EXPECT_TRUE(has_problem(problems, 11, "unknown key 'attitude[1].sett'"));
  EXPECT_TRUE(has_problem(problems, 13, "unknown key 'sampling.sample'"));
}

TEST(ParseProcedure, WrongTypesAreErrors) {
  const auto problems = parse_problems(
      "name = 3\n[[phase]]\nname = \"r\"\nfixture = { carrier = \"yes\" }\n"
      "[[attitude]]\nlabel = \"a\"\nphi = \"0\"\ngamma = 0\ntheta = 0\n"
      "[sampling]\nsamples = 2.5\n");
  EXPECT_TRUE(has_problem(problems, 1, "'name' must be a string"));
  EXPECT_TRUE(has_problem(problems, 4, "'phase[1].fixture.carrier' must be true or false"));
  EXPECT_TRUE(has_problem(problems, 7, "'attitude[1].phi' must be a number"));
  EXPECT_TRUE(has_problem(problems, 11, "'sampling.samples' must be an integer"));
}

TEST(ParseProcedure, MissingRequiredKeysAreErrors) {
  EXPECT_TRUE(has_problem(parse_problems("[[phase]]\nname = \"r\"\n" + kAttitude), 1,
                          "missing required key 'name'"));
  EXPECT_TRUE(has_problem(parse_problems("name = \"t\"\n" + kAttitude), 1, "missing [[phase]]"));
  const auto problems =
      parse_problems(kHeader + "[[attitude]]\nphi = 0\ngamma = 0\n[[generate]]\ncount = 3\n");
  EXPECT_TRUE(has_problem(problems, 4, "missing required key 'attitude[1].label'"));
  EXPECT_TRUE(has_problem(problems, 4, "missing required key 'attitude[1].theta'"));
  EXPECT_TRUE(has_problem(problems, 7, "missing required key 'generate[1].kind'"));
  EXPECT_TRUE(has_problem(parse_problems(kHeader), 1, "no attitudes"));
  EXPECT_TRUE(has_problem(parse_problems(kHeader + "[[phase]]\nprompt = \"x\"\n" + kAttitude), 4,
                          "missing required key 'phase[2].name'"));
}

TEST(ParseProcedure, DuplicateLabelsAreErrorsAtTheRepeat) {
  const auto problems = parse_problems(kHeader + kAttitude + kAttitude);
  EXPECT_TRUE(has_problem(problems, 9, "duplicate label 'a' (first at line 4)"));
  EXPECT_TRUE(has_problem(
      parse_problems(kHeader + "[[generate]]\nkind = \"paper\"\n"
                               "[[attitude]]\nlabel = \"t3\"\nphi = 0\ngamma = 0\ntheta = 0\n"),
      6, "duplicate label 't3' (first at line 4)"));
}

TEST(ParseProcedure, DuplicatePhaseNamesAreErrors) {
  EXPECT_TRUE(has_problem(parse_problems(kHeader + "[[phase]]\nname = \"reference\"\n" + kAttitude),
                          5, "repeats phase 'reference' of line 2"));
}

TEST(ParseProcedure, BadSetsAreErrors) {
  EXPECT_TRUE(has_problem(parse_problems(kHeader + kAttitude + "set = \"train\"\n"), 9,
                          "'attitude[1].set' must be \"fit\" or \"test\", not \"train\""));
  EXPECT_TRUE(
      has_problem(parse_problems(kHeader + "[[generate]]\nkind = \"sphere\"\ncount = 4\nset = 1\n"),
                  7, "'generate[1].set' must be a string"));
}

TEST(ParseProcedure, BadValueRangesAreErrors) {
  const auto problems = parse_problems(
      "name = \"t\"\nordering = \"fastest\"\n[[phase]]\nname = \"r\"\n" + kAttitude +
      "[sampling]\nsamples = 0\nrate_hz = 0\nsettle_s = 5\nsettle_timeout_s = 2\n"  // 10..14
      "max_stddev_nT = -1\nretries = -1\n"                                          // 15..16
      "[[generate]]\nkind = \"sphere\"\ncount = 0\n"                                // 17..19
      "[[generate]]\nkind = \"grid\"\nphi = { from = 0, to = 90, step = 0 }\n"      // 20..22
      "theta = { from = 10, to = 0, step = 5 }\n"                                   // 23
      "[[generate]]\nkind = \"cube\"\n"                                             // 24..25
      "[holdout]\nrandom = -2\n"                                                    // 26..27
      "[fit]\nmodel = \"quadratic\"\nloss = \"l1\"\nloss_scale_nT = 0\n"            // 28..31
      "[lab_field]\ninclination_deg = 100\n");                                      // 32..33
  EXPECT_TRUE(has_problem(problems, 2, "'ordering' must be \"as-written\" or \"shortest-time\""));
  EXPECT_TRUE(has_problem(problems, 11, "'sampling.samples' must be 1 .. 100000"));
  EXPECT_TRUE(has_problem(problems, 12, "'sampling.rate_hz' must be above 0"));
  EXPECT_TRUE(has_problem(problems, 14, "settle_timeout_s must be at least settle_s"));
  EXPECT_TRUE(has_problem(problems, 15, "'sampling.max_stddev_nT' must be above 0"));
  EXPECT_TRUE(has_problem(problems, 16, "'sampling.retries' must be 0 .. 100"));
  EXPECT_TRUE(has_problem(problems, 19, "'generate[1].count' must be 1 .. 1000"));
  EXPECT_TRUE(has_problem(problems, 22, "'generate[2].phi.step' must be above 0"));
  EXPECT_TRUE(has_problem(problems, 23, "'generate[2].theta.to' must be at least 'from'"));
  EXPECT_TRUE(
      has_problem(problems, 25,
                  "'generate[3].kind' must be \"paper\", \"sphere\", \"grid\" or \"plane-scan\""));
  EXPECT_TRUE(has_problem(problems, 27, "'holdout.random' must be at least 0"));
  EXPECT_TRUE(
      has_problem(problems, 29,
                  "'fit.model' must be \"affine\", \"scalar\", \"attitude\" or \"orthogonality\""));
  EXPECT_TRUE(has_problem(problems, 30, "'fit.loss' must be"));
  EXPECT_TRUE(has_problem(problems, 31, "'fit.loss_scale_nT' must be above 0"));
  EXPECT_TRUE(has_problem(problems, 33, "'lab_field.inclination_deg' must be -90 .. 90"));
}

// Issue 10: phi = 1e308 ran, and was fitted on rotations the table never made.
TEST(ParseProcedure, AnglesBeyondTenTurnsAreErrors) {
  const auto problems = parse_problems(
      kHeader +
      "[[attitude]]\nlabel = \"a\"\nphi = 1e308\ngamma = 0\ntheta = 0\n"        // 4..8
      "[[attitude]]\nlabel = \"b\"\nphi = 0\ngamma = -3600.5\ntheta = 0\n"      // 9..13
      "[[generate]]\nkind = \"grid\"\nphi = { from = 0, to = 4000, step = 90 }\n"  // 14..16
      "theta = 5000\n");                                                        // 17
  EXPECT_TRUE(has_problem(problems, 6, "'attitude[1].phi' must be within +-3600 degrees"));
  EXPECT_TRUE(has_problem(problems, 12, "'attitude[2].gamma' must be within +-3600"));
  EXPECT_TRUE(has_problem(problems, 16, "'generate[1].phi.to' must be within +-3600"));
  EXPECT_TRUE(has_problem(problems, 17, "'generate[1].theta' must be within +-3600"));
}

// Issue 10: an 80 KB file with a 40 000-segment dotted header overflowed toml++'s stack.
TEST(ParseProcedure, AHugeDottedHeaderIsAnErrorAtItsLineNotACrash) {
  std::string key = "a";
  for (int i = 0; i < 40000; ++i) key += ".a";
  EXPECT_TRUE(has_problem(parse_problems(kHeader + "[" + key + "]\n"), 4, "dotted parts"));
}

TEST(ParseProcedure, FitSourcesNameSessionsAndTheSensorsModel) {
  const Procedure p = parse_procedure(kHeader + kAttitude +
                                          "[fit]\nmodel = \"attitude\"\northogonality_from = 3\n"
                                          "lab_field_from = 4\ncompose = \"scalar\"\n",
                                      "p.toml");
  EXPECT_EQ(p.fit_sources.orthogonality_from, 3);
  EXPECT_EQ(p.fit_sources.lab_field_from, 4);
  EXPECT_EQ(p.fit_sources.compose, solver::Model::kScalar);
  EXPECT_FALSE(parse_procedure(kHeader + kAttitude, "p.toml").fit_sources.compose);

  const auto problems = parse_problems(kHeader + kAttitude +
                                       "[fit]\northogonality_from = 0\ncompose = \"affine\"\n");
  const int fit_line = 4 + static_cast<int>(std::count(kAttitude.begin(), kAttitude.end(), '\n'));
  EXPECT_TRUE(has_problem(problems, fit_line + 1, "must be a session id"));
  EXPECT_TRUE(has_problem(problems, fit_line + 2, "must be \"attitude\" or \"scalar\""));
}

TEST(ParseProcedure, ErrorMessageListsEveryProblemWithFileAndLine) {
  try {
    parse_procedure("name = 1\n[[phase]]\nname = 2\n" + kAttitude, "p.toml");
    FAIL() << "no error";
  } catch (const ProcedureError& e) {
    EXPECT_EQ(e.file(), "p.toml");
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(std::string(e.what()),
              "p.toml:1: 'name' must be a string\np.toml:3: 'phase[1].name' must be a string");
  }
}

TEST(ParseProcedure, HoldoutTooLargeIsAnErrorAtItsLine) {
  EXPECT_TRUE(has_problem(parse_problems(kHeader + kAttitude + "[holdout]\nrandom = 2\n"), 9,
                          "holdout of 2 attitudes, but there are 1 fit attitudes"));
}

TEST(ParseProcedure, RandomHoldoutIsDeterministicBySeed) {
  auto with_seed = [](int seed) {
    const Procedure p = parse_procedure(kHeader +
                                            "[[generate]]\nkind = \"grid\"\n"
                                            "phi = { from = 0, to = 330, step = 30 }\n"
                                            "[holdout]\nrandom = 4\nseed = " +
                                            std::to_string(seed) + "\n",
                                        "test.toml");
    std::vector<std::string> test;
    for (const auto& a : p.attitudes)
      if (a.set == solver::ReadingSet::kTest) test.push_back(a.label);
    return test;
  };
  const auto first = with_seed(7);
  EXPECT_EQ(first.size(), 4u);
  EXPECT_EQ(with_seed(7), first);
  EXPECT_NE(with_seed(8), first);
}

TEST(ParseProcedure, LoadProcedureNamesAMissingFile) {
  try {
    load_procedure("/nonexistent/p.toml");
    FAIL() << "no error";
  } catch (const ProcedureError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/p.toml: cannot read the procedure file");
  }
}

}  // namespace
}  // namespace rig::procedures
