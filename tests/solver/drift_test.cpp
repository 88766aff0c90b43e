// The lab field's drift removed from the paired model by a reference magnetometer (issue 28,
// item 3): the reference interpolated onto the readings' times, never across a long gap, and the
// paired fit recovering the truth under drift with it, measurably off without it.
#include "rig/solver/drift.h"

#include <gtest/gtest.h>

#include <random>

#include "simulation.h"

namespace rig::solver {
namespace {

using testing::kSiteField_nT;
using testing::random_attitude;
using testing::realistic_truth;
using testing::rotation;

// One step of a random walk of `nT_per_sqrt_min` over dt seconds, 1 sigma per axis.
double walk_nt_step(double nT_per_sqrt_min, double dt_s) {
  return nT_per_sqrt_min * std::sqrt(dt_s / 60.0);
}

TEST(ReferenceTrack, IsInterpolatedBetweenSamplesButNeverAcrossAGap) {
  ReferenceTrack track;
  track.max_gap_s = 2.0;
  track.t_s = {0.0, 1.0, 2.0, 6.0, 7.0, 8.0};
  track.field_nT = {Vec3(0, 0, 0),  Vec3(10, 0, 0), Vec3(20, 0, 0),
                    Vec3(60, 0, 0), std::nullopt,   Vec3(80, 0, 0)};
  EXPECT_EQ(*reference_at(track, 0.5), Vec3(5, 0, 0));
  EXPECT_EQ(*reference_at(track, 2.0), Vec3(20, 0, 0));
  EXPECT_FALSE(reference_at(track, 4.0));  // 4 s between samples: longer than max_gap_s
  EXPECT_FALSE(reference_at(track, 7.5));  // a failed read: the reference was not there
  EXPECT_FALSE(reference_at(track, 6.5));
  EXPECT_FALSE(reference_at(track, -0.1));  // off the track
  EXPECT_FALSE(reference_at(track, 8.1));
  EXPECT_NEAR(track_range_nT(track), 80.0, 1e-12);
}

// A paired calibration on a drifting day: each reference phase sampled minutes before its
// carrier phase, the field walking meanwhile and a 20 nT step (a lift) during part of it.
struct DriftingRun {
  std::vector<ReadingPair> pairs;
  std::vector<PairTiming> timings;
  ReferenceTrack track;
};

DriftingRun drifting_run(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);  // per axis, the mean of a step's samples
  std::normal_distribution<double> walk_step(0.0, 3.0 * std::sqrt(1.0 / 60.0));  // 3 nT/sqrt(min)
  const auto truth = realistic_truth();
  DriftingRun run;
  run.track.max_gap_s = 5.0;
  // The reference every second for 30 minutes: the lab field plus the drift, plus 0.2 nT noise.
  std::vector<Vec3> drift{Vec3::Zero()};
  for (int t = 1; t <= 1800; ++t) {
    Vec3 next = drift.back();
    for (int k = 0; k < 3; ++k) next(k) += walk_step(rng);
    drift.push_back(next);
  }
  const auto drift_at = [&](double t) {
    Vec3 d = drift[static_cast<std::size_t>(t)];
    if (t >= 1000.0 && t < 1060.0) d += Vec3(20.0, -8.0, 5.0);  // the lift, 60 s
    return d;
  };
  std::normal_distribution<double> reference_noise(0.0, 0.2);
  for (int t = 0; t <= 1800; ++t) {
    run.track.t_s.push_back(t);
    run.track.field_nT.push_back(
        kSiteField_nT + drift_at(t) +
        Vec3(reference_noise(rng), reference_noise(rng), reference_noise(rng)));
  }
  // 24 attitudes: the reference phase over the first 12 minutes, the carrier phase after.
  constexpr int kAttitudes = 24;
  for (int i = 0; i < kAttitudes; ++i) {
    const Attitude a = random_attitude(rng);
    const Mat3 r = rotation(a);
    const double t_ref = 20.0 + 30.0 * i + 0.4;
    const double t_car = 900.0 + 30.0 * i + 0.7;
    const Vec3 f_ref = r.transpose() * (kSiteField_nT + drift_at(t_ref));
    const Vec3 f_car = r.transpose() * (kSiteField_nT + drift_at(t_car));
    const Vec3 n1(noise(rng), noise(rng), noise(rng)), n2(noise(rng), noise(rng), noise(rng));
    run.pairs.push_back(make_vector_pair("a" + std::to_string(i),
                                         i % 4 == 3 ? ReadingSet::kTest : ReadingSet::kFit, a,
                                         f_ref + n1, truth.A * f_car + truth.b + n2));
    run.timings.push_back({{t_ref}, {t_car}, r});
  }
  return run;
}

TEST(PairedDrift, TheReferenceTakesTheDriftOutOfTheFit) {
  const DriftingRun run = drifting_run(5);
  FitOptions options;
  const FitResult uncorrected = fit(run.pairs, options);
  const PairedDriftCorrection corrected =
      correct_paired_drift(run.pairs, run.timings, smooth_track(run.track));
  EXPECT_EQ(corrected.without_reference, 0);
  const FitResult with_reference = fit(corrected.pairs, options);
  const auto truth = realistic_truth();
  // With the reference: the truth within the noise (0.3 nT per axis per reading).
  EXPECT_LT((with_reference.b - truth.b).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_LT(with_reference.fit_set.after.rms, 1.0);
  // Without it the drift between the phases (a walk of minutes and the lift) goes into b and
  // into the residuals: measurably off.
  EXPECT_GT((uncorrected.b - truth.b).cwiseAbs().maxCoeff(),
            2.0 * (with_reference.b - truth.b).cwiseAbs().maxCoeff());
  ASSERT_TRUE(uncorrected.test_set && with_reference.test_set);
  EXPECT_GT(uncorrected.test_set->after.rms, 2.0 * with_reference.test_set->after.rms);
}

TEST(PairedDrift, PairsInAGapAreCountedAndLeftAsTheyWere) {
  DriftingRun run = drifting_run(6);
  // The reference drops out for two minutes around the third pair's carrier phase.
  for (std::size_t i = 0; i < run.track.t_s.size(); ++i) {
    if (run.track.t_s[i] > 900.0 && run.track.t_s[i] < 1020.0) run.track.field_nT[i].reset();
  }
  const auto corrected = correct_paired_drift(run.pairs, run.timings, smooth_track(run.track));
  EXPECT_EQ(corrected.without_reference, 4);  // carrier phases at 900.7, 930.7, 960.7, 990.7 s
  EXPECT_EQ(*corrected.pairs[0].reference_nT, *run.pairs[0].reference_nT);
  EXPECT_NE(*corrected.pairs[5].reference_nT, *run.pairs[5].reference_nT);
  EXPECT_THROW(correct_paired_drift(run.pairs, {}, smooth_track(run.track)), std::invalid_argument);
}

// A still day (the field does not move) with a reference read every 0.4 s, 0.2 nT of its own
// noise: the correction must not add that noise to every reading. Taken at single points of the
// raw track it added about 0.25 nT per axis to each reference reading (two noisy points); the
// smoothed track averages it out.
ReferenceTrack noisy_track(unsigned seed, double walk_nT_per_sqrt_min) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  ReferenceTrack track;
  track.max_gap_s = 1.0;
  Vec3 drift = Vec3::Zero();
  const double step = walk_nt_step(walk_nT_per_sqrt_min, 0.4);
  for (int k = 0; k <= 2000; ++k) {
    if (k > 0) drift += step * Vec3(unit(rng), unit(rng), unit(rng));
    track.t_s.push_back(0.4 * k);
    track.field_nT.push_back(kSiteField_nT + drift + 0.2 * Vec3(unit(rng), unit(rng), unit(rng)));
  }
  return track;
}

TEST(ReferenceSmoothing, EstimatesTheReferencesNoiseAndTheWalkFromTheTrack) {
  const SmoothedTrack still = smooth_track(noisy_track(1, 0.0));
  EXPECT_NEAR(still.noise_nT, 0.2, 0.02);
  EXPECT_LT(still.walk_nT_per_sqrt_s, 0.05);
  const SmoothedTrack walking = smooth_track(noisy_track(2, 3.0));
  EXPECT_NEAR(walking.noise_nT, 0.2, 0.05);
  EXPECT_NEAR(walking.walk_nT_per_sqrt_s, 3.0 / std::sqrt(60.0), 0.08);
}

TEST(PairedDrift, AStillFieldIsNotMovedByTheReferencesOwnNoise) {
  const ReferenceTrack track = noisy_track(3, 0.0);
  std::mt19937 rng(4);
  std::vector<ReadingPair> pairs;
  std::vector<PairTiming> timings;
  for (int i = 0; i < 24; ++i) {
    const Attitude a = random_attitude(rng);
    const Vec3 f = rotation(a).transpose() * kSiteField_nT;
    pairs.push_back(make_vector_pair("a" + std::to_string(i), ReadingSet::kFit, a, f, f));
    // Ten samples at 10 Hz in each phase, the carrier phase 400 s after the reference phase.
    PairTiming t{{}, {}, rotation(a)};
    for (int s = 0; s < 10; ++s) {
      t.reference_times_s.push_back(10.0 + 15.0 * i + 0.1 * s);
      t.carrier_times_s.push_back(410.0 + 15.0 * i + 0.1 * s);
    }
    timings.push_back(t);
  }
  const PairedDriftCorrection corrected = correct_paired_drift(pairs, timings, smooth_track(track));
  double squares = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    squares += (*corrected.pairs[i].reference_nT - *pairs[i].reference_nT).squaredNorm();
  const double moved = std::sqrt(squares / (3.0 * static_cast<double>(pairs.size())));
  EXPECT_LT(moved, 0.05) << "per axis, RMS";
  // What the fit is told the correction adds (an upper bound: the two means' errors are
  // correlated on a still day and cancel in their difference).
  EXPECT_LT(corrected.correction_sigma_nT, 0.05);
  EXPECT_NEAR(corrected.reference_noise_nT, 0.2, 0.02);
}

}  // namespace
}  // namespace rig::solver
