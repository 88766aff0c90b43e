// summarize() and the names used at every interface.
#include "rig/solver/statistics.h"

#include <gtest/gtest.h>

#include <vector>

#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

TEST(Summarize, ComputesMinMaxMeanRmsAndMaxAbs) {
  const std::vector<double> errors{3.0, -4.0, 1.0};
  const ErrorStats stats = summarize(errors);
  EXPECT_EQ(stats.n, 3);
  EXPECT_DOUBLE_EQ(stats.min, -4.0);
  EXPECT_DOUBLE_EQ(stats.max, 3.0);
  EXPECT_DOUBLE_EQ(stats.mean, 0.0);
  EXPECT_DOUBLE_EQ(stats.rms, std::sqrt(26.0 / 3.0));
  EXPECT_DOUBLE_EQ(stats.max_abs, 4.0);
}

TEST(Summarize, ReturnsZerosForNoErrors) {
  const ErrorStats stats = summarize({});
  EXPECT_EQ(stats.n, 0);
  EXPECT_EQ(stats.rms, 0.0);
  EXPECT_EQ(stats.max_abs, 0.0);
}

TEST(Names, RoundTripModelsLossesAndSets) {
  for (const Model m : {Model::kAffine, Model::kScalar})
    EXPECT_EQ(model_from_string(to_string(m)), m);
  for (const Loss l : {Loss::kL2, Loss::kHuber, Loss::kCauchy}) {
    EXPECT_EQ(loss_from_string(to_string(l)), l);
  }
  for (const ReadingSet s : {ReadingSet::kFit, ReadingSet::kTest}) {
    EXPECT_EQ(reading_set_from_string(to_string(s)), s);
  }
  EXPECT_FALSE(model_from_string("ellipsoid").has_value());
  EXPECT_FALSE(loss_from_string("L2").has_value());
  EXPECT_EQ(to_string(Loss::kHuber), "huber");
}

TEST(MakePair, DerivesTheTotalFromAReferenceVector) {
  const ReadingPair pair =
      make_vector_pair("a", ReadingSet::kTest, {1, 2, 3}, Vec3(3, 4, 12), Vec3(1, 1, 1));
  EXPECT_TRUE(pair.has_reference_vector());
  EXPECT_DOUBLE_EQ(pair.reference_total_nT, 13.0);
  const ReadingPair scalar = make_scalar_pair("b", ReadingSet::kFit, {}, 47000, Vec3(1, 1, 1));
  EXPECT_FALSE(scalar.has_reference_vector());
  EXPECT_DOUBLE_EQ(scalar.reference_total_nT, 47000);
}

}  // namespace
}  // namespace rig::solver
