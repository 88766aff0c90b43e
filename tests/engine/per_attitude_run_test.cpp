// `order = "per-attitude"` run by the engine against the simulator over Modbus TCP (issue 27):
// a fixture whose carrier slides in 2 simulated seconds, both phases at each attitude, the same
// steps as two tours, and a resume that starts at the right phase of an attitude.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "engine_fixture.h"
#include "rig/solver/fit.h"

namespace rig::testing {
namespace {

constexpr double kSwitch_s = 2.0;  // longer than the settle dwell: the engine must wait it out

class PerAttitudeRun : public EngineOnSimulator {
 protected:
  void SetUp() override {
    std::string text = drivers::load_default_profile().text;
    text.replace(text.find("[fixture.outputs]"), 17,
                 "[fixture]\nswitch_s = " + std::to_string(kSwitch_s) + "\n\n[fixture.outputs]");
    const auto file = dir_ / "switching.toml";
    std::ofstream(file) << text;
    SimDevice device;
    device.profile_file = file.string();
    start_simulator({}, drivers::default_truth(), device);
  }

  // paper.toml (13 attitudes, reference then carrier) in one tour.
  Prepared prepare_one_tour() {
    procedures::Procedure p = procedure("paper.toml");
    std::string text = p.text;
    text.insert(text.find("\n[[phase]]"), "\norder = \"per-attitude\"\n");
    p = procedures::parse_procedure(text, "paper-one-tour.toml");
    plan_sampling_ = procedures::sampling_rule(p, profile_);
    Prepared out{p, procedures::plan(p, profile_), 0};
    out.session = new_session(p);
    return out;
  }

  // Each stored step read the field of its phase: the carrier's with the carrier slid in (a
  // hundred nT and more from the reference's here), not a reading taken while it slid.
  void expect_fields_of_their_phase(int64_t session) {
    for (const db::Step& step : store_.steps(session)) {
      ASSERT_TRUE(step.mean_nT && step.measured) << step.label;
      const drivers::Attitude at{step.measured->phi_deg, step.measured->gamma_deg,
                                 step.measured->theta_deg};
      const Eigen::Vector3d expected = sim_->expected_field(at, step.phase == "carrier");
      EXPECT_LT((*step.mean_nT - expected).norm(), 20.0) << step.phase << " " << step.label;
    }
  }
};

TEST_F(PerAttitudeRun, TakesBothPhasesAtEachAttitudeAndFitsAsTwoToursDo) {
  const auto [proc, plan, session] = prepare_one_tour();
  ASSERT_GT(plan.total.switch_s, 0.0);
  procedures::StopRequest stop;
  double first_eta = -1;
  const auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (first_eta < 0) first_eta = p.eta_seconds;
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  // Before the first move the ETA is `rig validate`'s, the switch waits included.
  EXPECT_NEAR(first_eta, plan.total.total_s() / kSpeed, 1e-9);

  const auto steps = store_.steps(session);
  ASSERT_EQ(steps.size(), 26u);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].phase, i % 2 ? "carrier" : "reference") << i;
    EXPECT_EQ(steps[i].label, steps[i - i % 2].label) << i;  // the pair at one visit
  }
  expect_fields_of_their_phase(session);
  const auto pairs = store_.reading_pairs(session);
  ASSERT_EQ(pairs.size(), 13u);
  const auto result = solver::fit(pairs, proc.fit);
  EXPECT_LT(result.fit_set.after.rms, 5.0);
  EXPECT_TRUE(table_stopped());
}

TEST_F(PerAttitudeRun, StoppedBetweenTheTwoPhasesOfAnAttitudeResumesAtItsCarrierPhase) {
  const auto [proc, plan, session] = prepare_one_tour();
  procedures::StopRequest stop;
  int stored = 0;
  auto outcome = run(session, plan, stop, [&](const procedures::Progress& p) {
    if (p.state == procedures::RunState::kStoring && ++stored == 3) stop.request();
  });
  ASSERT_EQ(outcome.status, db::SessionStatus::kInterrupted);
  auto steps = store_.steps(session);
  ASSERT_EQ(steps.size(),
            3u);  // reference and carrier at the first attitude, reference at the second
  EXPECT_EQ(steps[2].phase, "reference");
  EXPECT_TRUE(table_stopped());

  procedures::StopRequest no_stop;
  outcome = run(session, plan, no_stop);
  ASSERT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
  EXPECT_EQ(outcome.steps_already_done, 3);
  steps = store_.steps(session);
  ASSERT_EQ(steps.size(), 26u);
  // The resume's first step: the carrier at the attitude whose reference was stored last.
  EXPECT_EQ(steps[3].phase, "carrier");
  EXPECT_EQ(steps[3].label, steps[2].label);
  std::set<std::pair<std::string, std::string>> unique;
  for (const auto& s : steps) unique.emplace(s.phase, s.label);
  EXPECT_EQ(unique.size(), steps.size()) << "a step was stored twice";
  expect_fields_of_their_phase(session);
  EXPECT_EQ(store_.reading_pairs(session).size(), 13u);
}

}  // namespace
}  // namespace rig::testing
