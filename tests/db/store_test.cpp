#include "rig/db/store.h"

#include <gtest/gtest.h>

#include <regex>

#include "fit_fixture.h"
#include "temp_db.h"

namespace rig::db {
namespace {

using solver::Vec3;
using testing::TempDir;

Step reference_step(int index, std::string label, const Vec3& field) {
  Step s{.phase = std::string(kReferencePhase), .index = index, .label = std::move(label)};
  s.commanded = {10.0 * index, 1, 2};
  s.mean_nT = field;
  s.status = StepStatus::kCompleted;
  return s;
}

Step carrier_step(int index, std::string label, const Vec3& field) {
  Step s = reference_step(index, std::move(label), field);
  s.phase = kCarrierPhase;
  s.commanded = {10.0 * index, 3, 4};
  return s;
}

TEST(Store, UtcNowIsIso8601WithMillisecondsAndZ) {
  EXPECT_TRUE(
      std::regex_match(utc_now_iso8601(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")))
      << utc_now_iso8601();
}

TEST(Store, CreatesAndReadsASessionWithEveryField) {
  TempDir dir;
  Store store(dir.db());
  NewSession s{.source = "run",
               .sensor = "HMC1",
               .operator_name = "ada",
               .notes = "n",
               .source_file = "f.csv",
               .source_sha256 = std::string(64, 'a'),
               .rig_profile = "[rig]",
               .procedure = "[procedure]",
               .host = "lab1",
               .tool_version = "0.1.0"};
  const int64_t id = store.create_session(s);
  const SessionRecord r = store.session(id);
  EXPECT_EQ(r.id, id);
  EXPECT_EQ(r.source, "run");
  EXPECT_EQ(r.sensor, "HMC1");
  EXPECT_EQ(r.operator_name, "ada");
  EXPECT_EQ(r.notes, "n");
  EXPECT_EQ(r.source_file, "f.csv");
  EXPECT_EQ(r.source_sha256, std::string(64, 'a'));
  EXPECT_EQ(r.rig_profile, "[rig]");
  EXPECT_EQ(r.procedure, "[procedure]");
  EXPECT_EQ(r.host, "lab1");
  EXPECT_EQ(r.tool_version, "0.1.0");
  EXPECT_EQ(r.status, SessionStatus::kCreated);
  EXPECT_EQ(r.readings, 0);
  EXPECT_FALSE(r.latest_fit);
  EXPECT_EQ(r.created.size(), 24u);
  EXPECT_EQ(r.updated, r.created);
}

TEST(Store, UnknownSessionIsNotFoundNamingIdAndFile) {
  TempDir dir;
  Store store(dir.db());
  try {
    store.session(42);
    FAIL();
  } catch (const NotFound& e) {
    EXPECT_EQ(std::string(e.what()), "no session 42 in " + dir.db().string());
  }
  EXPECT_THROW(store.set_session_status(42, SessionStatus::kRunning), NotFound);
  EXPECT_THROW(store.add_step(42, reference_step(0, "a", Vec3(1, 2, 3))), NotFound);
  EXPECT_THROW(store.reading_pairs(42), NotFound);
  EXPECT_THROW(store.add_event(42, "k", "m"), NotFound);
  EXPECT_THROW(store.fit(42), NotFound);
}

TEST(Store, SessionStatusChangesWithReason) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  store.set_session_status(id, SessionStatus::kInterrupted, "Ctrl-C");
  EXPECT_EQ(store.session(id).status, SessionStatus::kInterrupted);
  EXPECT_EQ(store.session(id).status_reason, "Ctrl-C");
  store.set_session_status(id, SessionStatus::kCompleted);
  EXPECT_EQ(store.session(id).status_reason, std::nullopt);
  for (auto status : {SessionStatus::kCreated, SessionStatus::kRunning, SessionStatus::kCompleted,
                      SessionStatus::kInterrupted, SessionStatus::kFailed}) {
    EXPECT_EQ(session_status_from_string(to_string(status)), status);
  }
  EXPECT_THROW(session_status_from_string("paused"), Error);
}

TEST(Store, StepWithSamplesRoundTrips) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  Step step = carrier_step(3, "x+", Vec3(1.5, -2.5, 3.5));
  step.set = solver::ReadingSet::kTest;
  step.measured = solver::Attitude{30.01, 2.99, 4.02};
  step.stddev_nT = Vec3(0.1, 0.2, 0.3);
  step.started = "2026-12-14T08:00:00.000Z";
  step.finished = "2026-12-14T08:00:05.000Z";
  const std::vector<Sample> samples = {{0.0, Vec3(1, 2, 3), 21.5}, {0.1, Vec3(4, 5, 6), {}}};
  const int64_t step_id = store.add_step(id, step, samples);

  const auto steps = store.steps(id);
  ASSERT_EQ(steps.size(), 1u);
  const StepRecord& r = steps[0];
  EXPECT_EQ(r.id, step_id);
  EXPECT_EQ(r.session_id, id);
  EXPECT_EQ(r.phase, "carrier");
  EXPECT_EQ(r.index, 3);
  EXPECT_EQ(r.label, "x+");
  EXPECT_EQ(r.set, solver::ReadingSet::kTest);
  EXPECT_EQ(r.commanded, step.commanded);
  EXPECT_EQ(r.measured, step.measured);
  EXPECT_EQ(r.mean_nT, step.mean_nT);
  EXPECT_EQ(r.stddev_nT, step.stddev_nT);
  EXPECT_EQ(r.total_nT, std::nullopt);
  EXPECT_EQ(r.started, step.started);
  EXPECT_EQ(r.finished, step.finished);
  EXPECT_EQ(r.status, StepStatus::kCompleted);
  EXPECT_EQ(r.sample_count, 2);

  const auto back = store.samples(step_id);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].t_s, 0.0);
  EXPECT_EQ(back[0].field_nT, Vec3(1, 2, 3));
  EXPECT_EQ(back[0].temperature_C, 21.5);
  EXPECT_EQ(back[1].field_nT, Vec3(4, 5, 6));
  EXPECT_EQ(back[1].temperature_C, std::nullopt);
}

TEST(Store, FailedStepInsideACallersTransactionRollsBackOnlyItself) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  Transaction transaction(store.database());
  store.add_step(id, reference_step(0, "a", Vec3(1, 2, 3)));
  // Same (session, phase, label): the UNIQUE constraint fails after the step row would be
  // written, and its savepoint undoes it without ending the caller's transaction.
  EXPECT_THROW(store.add_step(id, reference_step(1, "a", Vec3(1, 2, 3)),
                              std::vector<Sample>{{0, Vec3(1, 1, 1), {}}}),
               Error);
  store.add_step(id, reference_step(2, "b", Vec3(1, 2, 3)));
  transaction.commit();
  const auto steps = store.steps(id);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].label, "a");
  EXPECT_EQ(steps[1].label, "b");
}

TEST(Store, ReadingPairsJoinCompletedCarrierStepsWithReferencesByLabel) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  store.add_step(id, reference_step(0, "a", Vec3(3, 4, 0)));
  store.add_step(id, reference_step(1, "b", Vec3(0, 0, 1)));
  Step scalar = reference_step(2, "c", Vec3::Zero());
  scalar.mean_nT.reset();
  scalar.total_nT = 50000;
  store.add_step(id, scalar);
  store.add_step(id, reference_step(3, "lonely-reference", Vec3(1, 1, 1)));
  // Carrier steps stored out of plan order; "b" failed; "orphan" has no reference.
  store.add_step(id, carrier_step(2, "c", Vec3(7, 8, 9)));
  store.add_step(id, carrier_step(0, "a", Vec3(5, 6, 7)));
  Step failed = carrier_step(1, "b", Vec3(1, 1, 1));
  failed.status = StepStatus::kFailed;
  store.add_step(id, failed);
  store.add_step(id, carrier_step(4, "orphan", Vec3(1, 1, 1)));

  const auto pairs = store.reading_pairs(id);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].label, "a");
  EXPECT_EQ(pairs[0].reference_nT, Vec3(3, 4, 0));
  EXPECT_EQ(pairs[0].reference_total_nT, 5.0);
  EXPECT_EQ(pairs[0].measured_nT, Vec3(5, 6, 7));
  EXPECT_EQ(pairs[0].attitude, (solver::Attitude{0, 3, 4}));  // the carrier's commanded one
  EXPECT_EQ(pairs[1].label, "c");
  EXPECT_FALSE(pairs[1].has_reference_vector());
  EXPECT_EQ(pairs[1].reference_total_nT, 50000.0);
  EXPECT_EQ(pairs[1].measured_nT, Vec3(7, 8, 9));
  EXPECT_EQ(store.session(id).readings, 2);
  // The columns a fit reads: the same pairs, a scalar reference's vector absent as in a pair.
  const solver::ReadingColumns columns = store.reading_columns(id);
  ASSERT_EQ(columns.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const solver::ReadingPair pair = columns.pair(i);
    EXPECT_EQ(pair.label, pairs[i].label);
    EXPECT_EQ(pair.set, pairs[i].set);
    EXPECT_EQ(pair.attitude, pairs[i].attitude);
    EXPECT_EQ(pair.reference_nT, pairs[i].reference_nT);
    EXPECT_EQ(pair.reference_total_nT, pairs[i].reference_total_nT);
    EXPECT_EQ(pair.measured_nT, pairs[i].measured_nT);
  }
  EXPECT_THROW(store.reading_columns(42), NotFound);
}

TEST(Store, FitsAreStoredLosslesslyAndTheLatestShowsInSessions) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  const int64_t other = store.create_session({.source = "run", .tool_version = "t"});
  try {
    store.fit(id);
    FAIL();
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("session " + std::to_string(id)), std::string::npos);
  }
  auto result = testing::full_result();
  const int64_t first = store.add_fit(id, testing::full_options(), result);
  result.fit_set.after.rms = 42.5;
  const int64_t second = store.add_fit(id, solver::FitOptions{}, result);
  const int64_t foreign = store.add_fit(other, solver::FitOptions{}, result);
  EXPECT_LT(first, second);

  const FitRecord latest = store.fit(id);
  EXPECT_EQ(latest.id, second);
  EXPECT_EQ(latest.session_id, id);
  testing::expect_result_eq(latest.result, result);
  const FitRecord by_id = store.fit(id, first);
  testing::expect_result_eq(by_id.result, testing::full_result());
  testing::expect_options_eq(by_id.options, testing::full_options());
  try {
    store.fit(id, foreign);  // exists, but belongs to another session
    FAIL();
  } catch (const NotFound& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fit " + std::to_string(foreign)), std::string::npos) << what;
    EXPECT_NE(what.find("session " + std::to_string(id)), std::string::npos) << what;
  }
  EXPECT_THROW(store.fit(id, 999), NotFound);
  EXPECT_EQ(store.fits(id).size(), 2u);

  const auto sessions = store.sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].latest_fit, second);
  EXPECT_EQ(sessions[0].latest_fit_after_rms_nT, 42.5);
  EXPECT_EQ(sessions[1].latest_fit, foreign);
}

TEST(Store, CorruptStoredFitJsonIsAnErrorNamingTheFit) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  const int64_t fit_id = store.add_fit(id, solver::FitOptions{}, testing::full_result());
  Statement(store.database(), "UPDATE fits SET result = '{\"model\": 1}'").run();
  try {
    store.fit(id);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fit " + std::to_string(fit_id)), std::string::npos)
        << e.what();
  }
}

TEST(Store, EventsAreKeptInOrder) {
  TempDir dir;
  Store store(dir.db());
  const int64_t id = store.create_session({.source = "run", .tool_version = "t"});
  store.add_event(id, "state", "running");
  store.add_event(id, "fault", "turntable e-stop");
  const auto events = store.events(id);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, "state");
  EXPECT_EQ(events[1].message, "turntable e-stop");
  EXPECT_EQ(events[1].time.size(), 24u);
}

}  // namespace
}  // namespace rig::db
