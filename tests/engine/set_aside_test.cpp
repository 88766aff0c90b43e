// Never lose a reading that was taken (issue 26's "stop now", and a fault mid-block): the
// samples of a block cut short are stored set aside once the table is stopped, and a block taken
// again as unstable is stored beside its step. No fit reads them.
#include <gtest/gtest.h>

#include <thread>

#include "engine_fixture.h"
#include "rig/db/set_aside_blocks.h"

namespace rig::testing {
namespace {

class SetAsideOnSimulator : public EngineOnSimulator {
 protected:
  // 20 samples at 1 Hz: a block lasts 20 simulated seconds, half a real second at speed 40,
  // so that a stop or a fault lands inside it.
  Prepared prepare_long_blocks() {
    Prepared p = prepare("quick6.toml");
    plan_sampling_.samples_per_attitude = kSamples;
    plan_sampling_.rate_hz = 1.0;
    return p;
  }
  static constexpr int kSamples = 20;
};

TEST_F(SetAsideOnSimulator, AFaultInsideABlockKeepsTheSamplesItHadTaken) {
  const auto [proc, plan, session] = prepare_long_blocks();
  procedures::StopRequest stop;
  int blocks = 0;
  std::string label;
  EXPECT_THROW(run(session, plan, stop,
                   [&](const procedures::Progress& p) {
                     if (p.state != procedures::RunState::kSampling || ++blocks != 2) return;
                     label = p.attitude->label;
                     drivers::FaultSpec estop;
                     estop.kind = drivers::FaultSpec::Kind::kEstop;
                     estop.after_requests = 12;  // a few samples in: status and field each
                     sim_->inject(estop);
                   }),
               procedures::DeviceStop);
  EXPECT_TRUE(table_stopped());
  EXPECT_EQ(store_.steps(session).size(), 1u);  // the first step; the second never finished
  const auto kept = db::set_aside_blocks(store_, session);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].block.label, label);
  EXPECT_EQ(kept[0].block.phase, "reference");
  EXPECT_EQ(kept[0].block.attempt, 1);
  EXPECT_EQ(kept[0].block.reason.rfind("cut short: ", 0), 0u) << kept[0].block.reason;
  EXPECT_GT(kept[0].samples, 0);
  EXPECT_LT(kept[0].samples, kSamples);
  const auto samples = db::set_aside_samples(store_, kept[0].id);
  ASSERT_EQ(static_cast<int64_t>(samples.size()), kept[0].samples);
  // The lab field as the sensor saw it (tens of thousands of nT), not zeros.
  EXPECT_GT(samples[0].field_nT.norm(), 10'000.0);
  EXPECT_LT(samples.front().t_s, samples.back().t_s);
}

TEST_F(SetAsideOnSimulator, StopNowInsideABlockKeepsTheSamplesItHadTaken) {
  const auto [proc, plan, session] = prepare_long_blocks();
  procedures::StopRequest stop;
  int blocks = 0;
  std::jthread second_ctrl_c;
  const auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (p.state != procedures::RunState::kSampling || ++blocks != 2) return;
    // A fifth of the way into the block's half second; any time inside it will do.
    second_ctrl_c = std::jthread([&stop] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      stop.abandon("test: stop now");
    });
  });
  second_ctrl_c = {};
  EXPECT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  EXPECT_TRUE(table_stopped());
  EXPECT_EQ(store_.steps(session).size(), 1u);
  const auto kept = db::set_aside_blocks(store_, session);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].block.reason, "cut short: stop now");
  EXPECT_GT(kept[0].samples, 0);
  EXPECT_LT(kept[0].samples, kSamples);
}

TEST_F(SetAsideOnSimulator, ACleanRunSetsNothingAside) {
  const auto [proc, plan, session] = prepare("quick6.toml");
  procedures::StopRequest stop;
  ASSERT_EQ(run(session, plan, stop).status, db::SessionStatus::kCompleted);
  EXPECT_TRUE(db::set_aside_blocks(store_, session).empty());
}

}  // namespace
}  // namespace rig::testing
