// A batch run (issue 29) through the engine: four sensors on one simulator over Modbus TCP on
// loopback, one unit id each, a session each, sampled in the same window of every step.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "batch_engine_fixture.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/solver/fit.h"

namespace rig::testing {
namespace {

TEST_F(BatchEngine, ANoisySensorHasItsStepsMarkedUnstableAndTheOthersAreUntouched) {
  start_batch(4, {drivers::parse_fault("noise=400/slot3")});
  const Batch b = prepare_batch("paper.toml");
  procedures::StopRequest stop;
  const auto outcome = run_batch(b, stop);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  for (std::size_t i = 0; i < 4; ++i) {
    const int64_t s = b.sessions[i];
    EXPECT_EQ(store_.session(s).status, db::SessionStatus::kCompleted) << i;
    ASSERT_EQ(store_.steps(s).size(), 26u) << i;
    if (i == 2) {
      EXPECT_EQ(unstable_steps(s), 26) << "the noisy sensor";
      continue;
    }
    EXPECT_EQ(unstable_steps(s), 0) << i;
    // Untouched: never retaken, and fitted to its own noise.
    for (const auto& e : store_.events(s)) EXPECT_NE(e.kind, "unstable") << i << e.message;
    const auto result = solver::fit(store_.reading_pairs(s), b.procedure.fit);
    EXPECT_LT(result.fit_set.after.rms, 5.0) << i;
  }
  // The same window: every sensor's step has the same commanded and measured attitude, and
  // each its own field.
  const auto first = store_.steps(b.sessions[0]);
  const auto second = store_.steps(b.sessions[1]);
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].measured->phi_deg, second[k].measured->phi_deg);
    EXPECT_NE(first[k].mean_nT->x(), second[k].mean_nT->x());
  }
  EXPECT_TRUE(table_stopped());
}

TEST_F(BatchEngine, ASensorThatStopsAnsweringIsSaidAtOnceAndTheOthersComplete) {
  start_batch(3);
  const Batch b = prepare_batch("quick6.toml");
  procedures::StopRequest stop;
  std::vector<std::string> notices;
  int stored = 0;
  const auto outcome = run_batch(
      b, stop,
      [&](const procedures::Progress& p) {
        if (p.state == procedures::RunState::kStoring && p.message.empty() && ++stored == 2)
          sim_->inject(drivers::parse_fault("silence/slot2"));
      },
      &notices);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("sensor slot2 (SN-2) stopped answering"), std::string::npos)
      << notices[0];
  const auto failed = store_.session(b.sessions[1]);
  EXPECT_EQ(failed.status, db::SessionStatus::kFailed);
  EXPECT_NE(failed.status_reason->find("stopped answering"), std::string::npos);
  EXPECT_EQ(store_.steps(b.sessions[1]).size(), 2u);  // those taken before
  for (const int64_t s : {b.sessions[0], b.sessions[2]}) {
    EXPECT_EQ(store_.session(s).status, db::SessionStatus::kCompleted);
    EXPECT_EQ(store_.steps(s).size(), 6u);
  }
}

TEST_F(BatchEngine, SensorsBehindOneMultiplexerAreSampledTogetherEachIntoItsOwnSession) {
  // One unit id, contiguous register maps: each tick reads the three in one request.
  start_profile(with_magnetometers(drivers::load_default_profile().text,
                                   multiplexer_magnetometers_toml(3, 9)));
  const Batch b = prepare_batch("quick6.toml");
  procedures::StopRequest stop;
  const auto outcome = run_batch(b, stop);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  std::vector<std::vector<db::StepRecord>> steps;
  for (const int64_t s : b.sessions) {
    EXPECT_EQ(store_.session(s).status, db::SessionStatus::kCompleted);
    steps.push_back(store_.steps(s));
    ASSERT_EQ(steps.back().size(), 6u);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NE(steps[0][k].mean_nT->x(), steps[1][k].mean_nT->x()) << k;
    EXPECT_NE(steps[1][k].mean_nT->x(), steps[2][k].mean_nT->x()) << k;
  }
}

TEST_F(BatchEngine, ResumeContinuesTheWholeBatchWithNothingDuplicated) {
  start_batch(3);
  const Batch b = prepare_batch("quick6.toml");
  procedures::StopRequest stop;
  int stored = 0;
  auto outcome = run_batch(b, stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 3) stop.request();
  });
  EXPECT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  for (const int64_t s : b.sessions) {
    EXPECT_EQ(store_.steps(s).size(), 3u);
    EXPECT_EQ(store_.session(s).status, db::SessionStatus::kInterrupted);
  }
  procedures::StopRequest no_stop;
  outcome = run_batch(b, no_stop);
  EXPECT_EQ(outcome.status, db::SessionStatus::kCompleted);
  EXPECT_EQ(outcome.steps_already_done, 3);
  for (const int64_t s : b.sessions) {
    const auto steps = store_.steps(s);
    std::set<std::string> labels;
    for (const auto& step : steps) labels.insert(step.label);
    EXPECT_EQ(labels.size(), 6u);
    EXPECT_EQ(steps.size(), 6u) << "a step stored twice";
    EXPECT_EQ(store_.session(s).status, db::SessionStatus::kCompleted);
  }
}

}  // namespace
}  // namespace rig::testing
