// The summary stored with each fit (issue 25; schema v14): the session page and the HTML report
// drawn from it are byte for byte those drawn from the fit's readings, on the fixtures rig wrote
// at schemas v4, v5, v8 and v12 (fitted again), on 10^5 imported readings and on a run's
// session; a summary of another version, or one that does not decode, is ignored; a fit of a
// version-12 database (none) still renders; a deleted session takes its fits' summaries along.
#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>

#include "app_test_util.h"
#include "review/report_summary.h"  // rig/app's private header: the summary from the store
#include "rig/app/common/profiles.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"
#include "rig/app/run/run.h"
#include "rig/db/fit_summaries.h"
#include "rig/drivers/simulator.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

const std::vector<ReadingPage> kPages = {
    ReadingPage{}, ReadingPage{7, 3, ""}, ReadingPage{2100, 50, "/sessions/1?"},
    ReadingPage{0, INT64_MAX, ""}, ReadingPage{1 << 30, 5, ""}};

// The page of the session's fit drawn from the store (its summary, when it has one) against the
// page drawn from its readings in memory (which never reads a summary), on every page of kPages.
void expect_pages_as_from_the_readings(const db::Store& store, int64_t session, int64_t fit) {
  const Report full = load_report(store, session, fit);
  const Report left = load_report(store, session, fit, db::FitReadings::kWithout);
  for (const ReadingPage& page : kPages)
    EXPECT_EQ(render_report_html(left, store, std::nullopt, "test", page),
              render_report_html(full, store, std::nullopt, "test", page))
        << "session " << session << " fit " << fit << " offset " << page.offset;
}

int64_t fit_again(db::Store& store, int64_t session) {
  return fit_and_store(store, session, fit_request({}, store.session(session))).fit.id;
}

TEST(FitSummary, DrawsTheFixturesPagesAsTheirReadingsDo) {
  TempDir dir;
  std::vector<std::string> fixtures = kSchemaFixtures;
  fixtures.push_back("schema-v12/v12.db");
  for (const std::string& name : fixtures) {
    db::Store store = copied_fixture(dir.path(), name);
    int fitted = 0;
    for (const auto& session : store.sessions()) {
      if (!session.latest_fit) continue;
      // Their own fits have no summary (stored before v13): drawn from the readings.
      EXPECT_FALSE(db::fit_summary(store, *session.latest_fit)) << name;
      expect_pages_as_from_the_readings(store, session.id, *session.latest_fit);
      const int64_t fit = fit_again(store, session.id);
      ASSERT_TRUE(db::fit_summary(store, fit)) << name << " session " << session.id;
      expect_pages_as_from_the_readings(store, session.id, fit);
      ++fitted;
    }
    EXPECT_GT(fitted, 0) << name;
  }
}

TEST(FitSummary, DrawsAHundredThousandReadingsAsTheReadingsDoAndIgnoresWhatItCannotRead) {
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  const int64_t session = import_generated(store, 100000);
  const int64_t fit = *store.session(session).latest_fit;
  const auto summary = db::fit_summary(store, fit);
  ASSERT_TRUE(summary);
  EXPECT_LT(summary->bytes.size(), 48u * 1024) << "compact: bounded, not per reading";
  expect_pages_as_from_the_readings(store, session, fit);
  // A summary drawn wrong would show: its count of readings changed is another page.
  const Report left = load_report(store, session, fit, db::FitReadings::kWithout);
  const std::string page = render_report_html(left, store, std::nullopt, "test", {});
  std::vector<std::byte> changed = summary->bytes;
  changed[0] ^= std::byte{1};
  db::put_fit_summary(store, fit, summary->version, changed);
  EXPECT_NE(render_report_html(left, store, std::nullopt, "test", {}), page);
  // Of a version this build does not know, or cut short: ignored, the readings read.
  db::put_fit_summary(store, fit, summary->version + 1, changed);
  EXPECT_EQ(render_report_html(left, store, std::nullopt, "test", {}), page);
  db::put_fit_summary(store, fit, summary->version,
                      std::span(summary->bytes).first(summary->bytes.size() - 1));
  EXPECT_EQ(render_report_html(left, store, std::nullopt, "test", {}), page);
}

// A fit just made summarizes its readings and its pairs' fields from memory (issue 25): the
// bytes are those of the summary read back through the store, as it was made before, below and
// above kMaxMarks readings (one pass and two), l2 and huber (outliers flagged).
TEST(FitSummary, FromMemoryIsTheSummaryTheStoreWouldGive) {
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  for (const std::size_t n : {std::size_t{1500}, std::size_t{6000}}) {
    for (const char* loss : {"l2", "huber"}) {
      const int64_t session = import_generated(store, n);
      FitChoices choices;
      choices.loss = loss;
      const int64_t fit =
          fit_and_store(store, session, fit_request(choices, store.session(session))).fit.id;
      const auto made = db::fit_summary(store, fit);
      ASSERT_TRUE(made);
      internal::store_fit_summary(store, session, fit);  // the readings and fields from the store
      const auto read = db::fit_summary(store, fit);
      ASSERT_TRUE(read);
      EXPECT_TRUE(made->bytes == read->bytes) << n << " readings, " << loss;
    }
  }
}

TEST(FitSummary, DrawsARunsSessionAsItsReadingsDo) {
  drivers::SimOptions options;
  options.profile = load_rig_profile({});
  options.port = 0;
  options.speed = 50.0;
  drivers::Simulator sim(options);
  sim.start();
  const drivers::RigProfile profile =
      load_rig_profile({"", sim.host() + ":" + std::to_string(sim.port())});
  TempDir dir;
  db::Store store = open_store(dir / "rig.db", StoreAccess::kCreate);
  const RunPlan run = plan_run(std::string(RIG_PROCEDURES_DIR) + "/quick6.toml", profile);
  const int64_t id = create_run_session(store, run, {});
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  struct Quiet final : RunObserver {
    void progress(const procedures::Progress&) override {}
    void note(const std::string&) override {}
  } quiet;
  const RunResult result = execute_run(store, id, run, {true, 50.0}, op, stop, quiet);
  sim.stop();
  ASSERT_TRUE(result.report);
  const int64_t fit = result.report->fit.id;
  EXPECT_TRUE(db::fit_summary(store, fit));
  expect_pages_as_from_the_readings(store, id, fit);
}

TEST(FitSummary, AVersion12DatabaseMigratesAndADeletedSessionTakesItsSummariesAlong) {
  TempDir dir;
  db::Store store = copied_fixture(dir.path(), "schema-v12/v12.db");
  EXPECT_EQ(store.database().schema_version(), 15);
  EXPECT_EQ(store.session(1).notes, "schema v12 fixture");
  EXPECT_FALSE(db::fit_summary(store, 1));
  const int64_t fit = fit_again(store, 1);
  EXPECT_TRUE(db::fit_summary(store, fit));
  store.delete_session(1);
  EXPECT_FALSE(db::fit_summary(store, fit));
  // A summary of no fit is refused (its foreign key).
  EXPECT_THROW(db::put_fit_summary(store, 99, 1, std::vector<std::byte>(4)), db::Error);
}

}  // namespace
}  // namespace rig::app::testing
