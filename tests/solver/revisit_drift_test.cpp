// The drift from revisits of one attitude (issue 28, item 3): differences of the revisit's
// readings turned into the table frame, linear between visits, flat at the ends, and a new
// phase starting where the last one ended. Expected values worked by hand.
#include "rig/solver/revisit_drift.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rig::solver {
namespace {

// 90 degrees about z (sensor -> table): sensor x is table y, sensor y is table -x.
Mat3 quarter_turn_about_z() {
  Mat3 r;
  r << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return r;
}

TEST(RevisitDrift, IsTheRevisitsDifferenceInTheTableFrameLinearBetweenVisits) {
  // The sensor reads 100 nT more on x at t = 10 than at t = 0, then 50 nT less on y at t = 20.
  const std::vector<RevisitVisit> visits = {
      {0.0, Vec3(1000, 2000, 3000), 0.25, 0},
      {10.0, Vec3(1100, 2000, 3000), 0.25, 0},
      {20.0, Vec3(1100, 1950, 3000), 0.25, 0},
  };
  const RevisitDrift d = revisit_drift(visits, quarter_turn_about_z(), -5.0, 30.0);
  // Sensor +x 100 is table +y 100; sensor -y 50 is table +x 50.
  EXPECT_EQ(*reference_at(d.track.track, 10.0), Vec3(0, 100, 0));
  EXPECT_EQ(*reference_at(d.track.track, 20.0), Vec3(50, 100, 0));
  EXPECT_EQ(*reference_at(d.track.track, 5.0), Vec3(0, 50, 0));     // halfway
  EXPECT_EQ(*reference_at(d.track.track, 15.0), Vec3(25, 100, 0));  // halfway
  EXPECT_EQ(*reference_at(d.track.track, -5.0), Vec3(0, 0, 0));     // flat before the first
  EXPECT_EQ(*reference_at(d.track.track, 30.0), Vec3(50, 100, 0));  // and after the last
  EXPECT_FALSE(reference_at(d.track.track, 30.5));                  // off the run
  ASSERT_EQ(d.steps_nT.size(), 3u);
  EXPECT_EQ(d.steps_nT[1], Vec3(100, 0, 0));
  EXPECT_EQ(d.steps_nT[2], Vec3(0, -50, 0));
  EXPECT_DOUBLE_EQ(d.drift_nT[2], std::sqrt(50.0 * 50.0 + 100.0 * 100.0));
  EXPECT_DOUBLE_EQ(d.moved_nT, std::sqrt(50.0 * 50.0 + 100.0 * 100.0));
  EXPECT_DOUBLE_EQ(d.track.noise_nT, 0.5);
  // A mean over a step's sample times: of 5 and 15 s, (0,50,0) and (25,100,0).
  const auto mean = reference_mean(d.track, {5.0, 15.0});
  ASSERT_TRUE(mean);
  EXPECT_EQ(mean->field_nT, Vec3(12.5, 75, 0));
}

// The carrier adds 400 nT to the reading: not drift. Within each phase the field moves 10 nT
// on z; between the phases' visits (the change-over) it is held.
std::vector<RevisitVisit> two_phases() {
  return {
      {0.0, Vec3(0, 0, 100), 0.0, 0},
      {10.0, Vec3(0, 0, 110), 0.0, 0},
      {20.0, Vec3(400, 0, 110), 0.0, 1},
      {30.0, Vec3(400, 0, 120), 0.0, 1},
  };
}

TEST(RevisitDrift, ANewPhaseStartsWhereTheLastOneEnded) {
  const RevisitDrift d = revisit_drift(two_phases(), Mat3::Identity(), 0.0, 30.0);
  EXPECT_EQ(*reference_at(d.track.track, 15.0), Vec3(0, 0, 10));
  EXPECT_EQ(*reference_at(d.track.track, 20.0), Vec3(0, 0, 10));
  EXPECT_EQ(*reference_at(d.track.track, 25.0), Vec3(0, 0, 15));
  EXPECT_EQ(*reference_at(d.track.track, 30.0), Vec3(0, 0, 20));
  EXPECT_EQ(d.steps_nT[2], Vec3::Zero());
  EXPECT_DOUBLE_EQ(d.moved_nT, 20.0);
}

TEST(RevisitDrift, TakesOutThePairedModelsDriftBetweenItsPhases) {
  // A pair whose reference phase was read at t = 0 and its carrier phase at t = 30, when the
  // field had moved by (0, 0, 20) nT: the reference is moved by that, turned into the sensor
  // frame of its own attitude (here the identity).
  const RevisitDrift d = revisit_drift(two_phases(), Mat3::Identity(), 0.0, 30.0);
  ReadingPair pair;
  pair.reference_nT = Vec3(48000, 0, 0);
  pair.reference_total_nT = 48000;
  pair.measured_nT = Vec3(48500, 0, 20);
  const auto corrected = correct_paired_drift({pair}, {{{0.0}, {30.0}, Mat3::Identity()}}, d.track);
  EXPECT_EQ(*corrected.pairs[0].reference_nT, Vec3(48000, 0, 20));
}

TEST(RevisitDrift, RefusesNoVisitsAndVisitsOutOfOrder) {
  EXPECT_THROW(revisit_drift({}, Mat3::Identity(), 0, 1), std::invalid_argument);
  EXPECT_THROW(
      revisit_drift({{2.0, Vec3::Zero(), 0, 0}, {1.0, Vec3::Zero(), 0, 0}}, Mat3::Identity(), 0, 3),
      std::invalid_argument);
  EXPECT_THROW(revisit_drift({{2.0, Vec3::Zero(), 0, 0}}, Mat3::Identity(), 3, 4),
               std::invalid_argument);
}

}  // namespace
}  // namespace rig::solver

namespace rig::solver {
namespace {

TEST(RevisitDrift, AJumpBetweenTwoVisitsLeavesTheTimeBetweenThemWithoutAnEstimate) {
  // Visits every 10 s, the field walking 1 nT a visit, then 20 nT more between 30 and 40 s (a
  // lift that came): no estimate strictly between those two visits, the others as before.
  std::vector<RevisitVisit> visits;
  const double z[] = {0, 1, 0, 1, 21, 22, 21, 22};
  for (int k = 0; k < 8; ++k) visits.push_back({10.0 * k, Vec3(0, 0, z[k]), 0.01, 0});
  const RevisitDrift d = revisit_drift(visits, Mat3::Identity(), 0.0, 70.0);
  ASSERT_EQ(d.jumps, (std::vector<std::size_t>{4}));
  EXPECT_FALSE(reference_at(d.track.track, 31.0));
  EXPECT_FALSE(reference_at(d.track.track, 39.0));
  EXPECT_EQ(*reference_at(d.track.track, 30.0), Vec3(0, 0, 1));
  EXPECT_EQ(*reference_at(d.track.track, 40.0), Vec3(0, 0, 21));
  EXPECT_EQ(*reference_at(d.track.track, 45.0), Vec3(0, 0, 21.5));
  EXPECT_EQ(*reference_at(d.track.track, 25.0), Vec3(0, 0, 0.5));
  // A still run's steps, all alike: no jump.
  for (auto& v : visits) v.measured_nT.z() = static_cast<double>(&v - visits.data()) * 1.0;
  EXPECT_TRUE(revisit_drift(visits, Mat3::Identity(), 0.0, 70.0).jumps.empty());
}

}  // namespace
}  // namespace rig::solver
