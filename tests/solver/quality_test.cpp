// Quality gates: the sets on which a fit is worse than the raw data.
#include "rig/solver/quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rig/solver/fit.h"
#include "simulation.h"

namespace rig::solver {
namespace {

using testing::Simulation;

ErrorStats rms_of(int n, double rms) {
  ErrorStats stats;
  stats.n = n;
  stats.rms = rms;
  return stats;
}

SetSummary set(int n, double before_rms, double after_rms) {
  return {rms_of(n, before_rms), rms_of(n, after_rms)};
}

using Reasons = std::vector<std::string>;

TEST(QualityGates, AFitBetterThanTheRawDataOnEverySetHasNoReasons) {
  FitResult result;
  result.fit_set = set(20, 1500.0, 9.5);
  result.test_set = set(6, 1400.0, 11.0);
  result.cross_validation = set(20, 1500.0, 10.4);
  result.cross_validation_method = "leave-one-out";
  EXPECT_EQ(reasons_worse_than_raw(result), Reasons{});
}

TEST(QualityGates, ATestSetWorseThanBeforeIsNamedWithBothRms) {
  FitResult result;
  result.fit_set = set(18, 1678.2, 3.1);
  result.test_set = set(6, 1678.2, 4585.0);
  EXPECT_EQ(reasons_worse_than_raw(result),
            Reasons{"after RMS on the test set 4585.0 nT is worse than before (1678.2 nT)"});
}

TEST(QualityGates, EverySetThatIsWorseIsListedInOrder) {
  FitResult result;
  result.fit_set = set(4, 10.04, 10.06);
  result.test_set = set(6, 9.0, 25.24);
  result.cross_validation = set(4, 10.04, 31.0);
  result.cross_validation_method = "leave-one-out";
  EXPECT_EQ(reasons_worse_than_raw(result),
            (Reasons{"after RMS on the fit set 10.1 nT is worse than before (10.0 nT)",
                     "after RMS on the test set 25.2 nT is worse than before (9.0 nT)",
                     "after RMS in cross-validation (leave-one-out) 31.0 nT is worse than "
                     "before (10.0 nT)"}));
}

TEST(QualityGates, EqualIsNotWorseAndEmptySetsAreSkipped) {
  FitResult result;
  result.fit_set = set(10, 12.0, 12.0);
  result.test_set = set(0, 0.0, 0.0);
  result.cross_validation = SetSummary{rms_of(0, 0.0), rms_of(0, 7.0)};
  EXPECT_EQ(reasons_worse_than_raw(result), Reasons{});
}

TEST(QualityGates, ANotANumberAfterRmsIsWorse) {
  FitResult result;
  result.fit_set = set(10, 12.0, std::nan(""));
  ASSERT_EQ(reasons_worse_than_raw(result).size(), 1u);
  EXPECT_NE(reasons_worse_than_raw(result)[0].find("on the fit set"), std::string::npos);
}

TEST(QualityGates, AnOverfittedCorrectionOfAnIdealSensorIsCaughtOnTheTestSet) {
  // An ideal sensor (A = I, b = 0, 10 nT noise): the raw readings are as good as they get. 12
  // unknowns from 4 attitudes fit the noise exactly (fit set after RMS ~0) and amplify it on
  // the 30 held-out readings.
  Simulation sim;
  sim.truth.A = Mat3::Identity();
  sim.truth.b = Vec3::Zero();
  FitOptions options;
  options.cross_validate = false;
  const FitResult result = fit(testing::simulate(sim, 4, 30, 61), options);
  ASSERT_TRUE(result.test_set.has_value());
  ASSERT_GT(result.test_set->after.rms, result.test_set->before.rms);  // the premise
  const Reasons reasons = reasons_worse_than_raw(result);
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_EQ(reasons[0].rfind("after RMS on the test set ", 0), 0u) << reasons[0];
}

}  // namespace
}  // namespace rig::solver
