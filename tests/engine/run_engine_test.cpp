#include <gtest/gtest.h>

#include <set>

#include "engine_fixture.h"
#include "rig/solver/fit.h"

namespace rig::testing {
namespace {

TEST_F(EngineOnSimulator, PairedRunStoresEveryStepAndFitsToTheNoise) {
  const auto [proc, plan, session] = prepare("paper.toml");
  procedures::StopRequest stop;

  const auto outcome = run(session, plan, stop);
  EXPECT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  EXPECT_EQ(store_.session(session).status, db::SessionStatus::kCompleted);

  const auto steps = store_.steps(session);
  ASSERT_EQ(steps.size(), 26u);  // 13 attitudes, reference and carrier
  for (const auto& step : steps) {
    EXPECT_EQ(step.sample_count, proc.sampling.samples_per_attitude) << step.label;
    ASSERT_TRUE(step.measured) << step.label;
    EXPECT_NEAR(step.measured->phi_deg, step.commanded.phi_deg, 0.05) << step.label;
    // Stored as written, although the table was sent the long way round (up to 1152 deg).
    EXPECT_LT(step.commanded.phi_deg, 360.0) << step.label;
  }
  // Sample times count from the step's start, so they include the move and the settling.
  const auto samples = store_.samples(steps.front().id);
  ASSERT_FALSE(samples.empty());
  EXPECT_GT(samples.front().t_s, proc.sampling.settle_time.count() / 1000.0 / kSpeed);
  for (size_t i = 1; i < samples.size(); ++i) EXPECT_GT(samples[i].t_s, samples[i - 1].t_s);

  const auto pairs = store_.reading_pairs(session);
  ASSERT_EQ(pairs.size(), 13u);

  const auto result = solver::fit(pairs, proc.fit);
  // The simulator's carrier moves the total by hundreds to thousands of nT; after the fit,
  // what is left is the sensor noise (1.5 nT per axis, averaged over the samples).
  EXPECT_GT(result.fit_set.before.max_abs, 300.0);
  EXPECT_LT(result.fit_set.after.rms, 5.0);
  ASSERT_TRUE(result.test_set);
  EXPECT_LT(result.test_set->after.rms, 10.0);
  EXPECT_TRUE(table_stopped());
}

TEST_F(EngineOnSimulator, StopRequestEndsTheRunAfterTheStepAndResumeFinishesIt) {
  const auto [proc, plan, session] = prepare("quick6.toml");

  procedures::StopRequest stop;
  int stored = 0;
  auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 3) stop.request();
  });
  EXPECT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  EXPECT_EQ(store_.steps(session).size(), 3u);
  EXPECT_EQ(store_.session(session).status, db::SessionStatus::kInterrupted);
  EXPECT_TRUE(table_stopped());

  procedures::StopRequest no_stop;
  outcome = run(session, plan, no_stop);
  EXPECT_EQ(outcome.status, db::SessionStatus::kCompleted);
  EXPECT_EQ(outcome.steps_already_done, 3);
  const auto steps = store_.steps(session);
  std::set<std::pair<std::string, std::string>> unique;
  for (const auto& s : steps) unique.emplace(s.phase, s.label);
  EXPECT_EQ(unique.size(), steps.size()) << "a step was stored twice";
  EXPECT_EQ(static_cast<int>(steps.size()), outcome.steps_total);
}

TEST_F(EngineOnSimulator, EmergencyStopMidRunInterruptsWithTheReasonAndStopsTheTable) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  int stored = 0;
  EXPECT_THROW(run(session, plan, stop,
                   [&](const procedures::Progress& p) {
                     if (p.state == procedures::RunState::kStoring && ++stored == 2) {
                       drivers::FaultSpec estop;
                       estop.kind = drivers::FaultSpec::Kind::kEstop;
                       estop.after_requests = 3;
                       sim_->inject(estop);
                     }
                   }),
               procedures::DeviceStop);
  const auto session_record = store_.session(session);
  EXPECT_EQ(session_record.status, db::SessionStatus::kInterrupted);
  ASSERT_TRUE(session_record.status_reason);
  EXPECT_NE(session_record.status_reason->find("stop"), std::string::npos)
      << *session_record.status_reason;
  EXPECT_GE(store_.steps(session).size(), 2u);  // what was taken is kept
  EXPECT_TRUE(table_stopped());
}

// A link lost for good: the stop cannot be confirmed either, and that is what the run ends with
// (exit 3, "may still be moving"), not a quiet device error.
TEST_F(EngineOnSimulator, LinkLostAfterRetriesEndsWithAnUnconfirmedStop) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  profile_.turntable.stop_timeout = std::chrono::milliseconds(500);  // keeps the test short
  procedures::StopRequest stop;
  int stored = 0;
  EXPECT_THROW(run(session, plan, stop,
                   [&](const procedures::Progress& p) {
                     if (p.state == procedures::RunState::kStoring && ++stored == 1) {
                       drivers::FaultSpec drop;
                       drop.kind = drivers::FaultSpec::Kind::kDrop;
                       drop.count = 1000;  // every request from now on goes unanswered
                       sim_->inject(drop);
                     }
                   }),
               procedures::StopUnconfirmed);
  const db::SessionRecord s = store_.session(session);
  EXPECT_EQ(s.status, db::SessionStatus::kInterrupted);
  EXPECT_NE(s.status_reason.value_or("").find("MAY STILL BE MOVING"), std::string::npos)
      << s.status_reason.value_or("");
  EXPECT_EQ(store_.steps(session).size(), 1u);
}

}  // namespace
}  // namespace rig::testing
