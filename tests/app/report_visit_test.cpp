// A fit's readings visited a block at a time (issue 25): the numbers of the fit read whole,
// reading for reading, on the databases rig wrote at schemas v4, v5 and v8 and on 10^5 readings;
// the JSON and HTML reports drawn from the visit are those drawn from the whole; a stop ends
// the visit at the next block.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "rig/app/common/cancel.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

void expect_same_reading(const solver::ReadingResult& a, const solver::ReadingResult& b,
                         std::size_t i) {
  EXPECT_EQ(a.label, b.label) << i;
  EXPECT_EQ(a.set, b.set) << i;
  EXPECT_EQ(a.before_nT, b.before_nT) << i;  // to the last bit: the same evaluation
  EXPECT_EQ(a.after_nT, b.after_nT) << i;
  EXPECT_EQ(a.cv_after_nT, b.cv_after_nT) << i;
  EXPECT_EQ(a.vector_residual_nT.has_value(), b.vector_residual_nT.has_value()) << i;
  if (a.vector_residual_nT && b.vector_residual_nT) {
    EXPECT_EQ(*a.vector_residual_nT, *b.vector_residual_nT) << i;
  }
  EXPECT_EQ(a.outlier, b.outlier) << i;
}

std::string streamed(const Report& report, const db::Store& store) {
  std::string text;
  EXPECT_TRUE(write_report_json(report, store, [&text](std::string_view piece) {
    text += piece;
    return true;
  }));
  return text;
}

// Every fit of every session of `store`: visited, and its reports from the visit, against the
// fit read whole and the reports drawn from it.
int expect_every_fit_visits_as_read_whole(const db::Store& store) {
  int compared = 0;
  for (const auto& session : store.sessions())
    for (const auto& fit : store.fits(session.id)) {
      const auto& whole = fit.result.readings;
      std::size_t next = 0, blocks = 0;
      store.visit_fit_readings(
          session.id, fit.id, [&](std::size_t first, auto readings, auto pairs) {
            EXPECT_EQ(first, next);
            EXPECT_TRUE(pairs.empty() || pairs.size() == readings.size());
            for (std::size_t k = 0; k < readings.size() && first + k < whole.size(); ++k)
              expect_same_reading(readings[k], whole[first + k], first + k);
            next = first + readings.size();
            ++blocks;
            return true;
          });
      EXPECT_EQ(next, whole.size()) << "session " << session.id << " fit " << fit.id;
      EXPECT_GE(blocks, whole.size() / 1024);
      const Report full = load_report(store, session.id, fit.id);
      const Report left = load_report(store, session.id, fit.id, db::FitReadings::kWithout);
      EXPECT_TRUE(left.readings_in_store);
      const std::string text = streamed(left, store);
      EXPECT_EQ(text, report_json(full).dump(2) + "\n") << "session " << session.id;
      for (const ReadingPage& page : {ReadingPage{}, ReadingPage{7, 3, ""},
                                      ReadingPage{0, INT64_MAX, ""}, ReadingPage{1 << 30, 5, ""}})
        EXPECT_EQ(render_report_html(left, store, std::nullopt, "test", page),
                  render_report_html(full, store, std::nullopt, "test", page))
            << "session " << session.id << " fit " << fit.id << " offset " << page.offset;
      ++compared;
    }
  return compared;
}

class FitReadingsVisit : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(FitReadingsVisit, IsEveryFitOfTheV4V5AndV8DatabasesAsReadWhole) {
  for (const std::string& name : kSchemaFixtures) {
    const db::Store store = copied_fixture(dir_.path(), name);
    EXPECT_GT(expect_every_fit_visits_as_read_whole(store), 0) << name << " has no fit";
  }
}

TEST_F(FitReadingsVisit, IsAFitOfAHundredThousandReadingsAsReadWhole) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  import_generated(store, 100000);
  EXPECT_EQ(expect_every_fit_visits_as_read_whole(store), 1);
}

TEST_F(FitReadingsVisit, EndsAtTheBlockAfterAStopIsAsked) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const Report report =
      load_report(store, import_generated(store, 20000), std::nullopt, db::FitReadings::kWithout);
  std::stop_source stop;
  int blocks = 0, after_stop = 0;
  EXPECT_THROW(visit_report_readings(report, &store, stop.get_token(),
                                     [&](std::size_t, auto, auto) {
                                       if (stop.stop_requested()) ++after_stop;
                                       if (++blocks == 3) stop.request_stop();
                                       return true;
                                     }),
               Cancelled);
  EXPECT_EQ(blocks, 3) << "of " << 20000 / 1024 + 1;
  EXPECT_EQ(after_stop, 0);
  // A visitor that says no more ends it there, without an error.
  blocks = 0;
  visit_report_readings(report, &store, {}, [&](std::size_t, auto, auto) { return ++blocks < 2; });
  EXPECT_EQ(blocks, 2);
  // And the report drawn from the store stops too.
  EXPECT_THROW(render_report_sections(report, store, std::nullopt, "test", {}, stop.get_token()),
               Cancelled);
}

}  // namespace
}  // namespace rig::app::testing
