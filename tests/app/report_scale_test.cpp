// Reports at any size (issue 25): a fit of 10^5 readings renders in seconds, to a page of a
// bounded size that still states the solver's figures over every reading.
#include <gtest/gtest.h>

#include <chrono>

#include "app_test_util.h"
#include "rig/app/review/report_html.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

std::string one_decimal(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

class LargeReport : public ::testing::Test {
 protected:
  static constexpr std::size_t kReadings = 100000;
  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);

  Report fitted() { return load_report(store_, import_generated(store_, kReadings)); }
};

TEST_F(LargeReport, OfAHundredThousandReadingsIsBoundedAndStatesTheSolversFigures) {
  const Report report = fitted();
  ASSERT_EQ(report.fit.result.readings.size(), kReadings);
  const auto start = std::chrono::steady_clock::now();
  const std::string html = render_report_html(report, store_, std::nullopt, "test");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A generous bound: the page took 143 s at 10^5 when each reading's direction was found by
  // a scan of every step, and takes well under a second now (docs/benchmarks.md).
  EXPECT_LT(seconds, 30) << "quadratic again?";
  // What is drawn and listed is bounded: a few hundred kB, not 155 MB (1.55 kB a reading).
  EXPECT_LT(html.size(), 2'000'000u);
  EXPECT_LT(count(html, "<rect") + count(html, "<circle") + count(html, "<tr"), 30000);
  for (const auto id : kReportHtmlSections)
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\""), std::string::npos) << id;
  // Densities in place of 10^5 marks a figure, the worst drawn and named.
  const std::string errors = section(html, "errors");
  EXPECT_EQ(count(errors, "class=\"chart density\""), 3) << "fit before, fit after, test after";
  EXPECT_EQ(count(section(html, "residuals"), "class=\"chart density\""), 1);
  EXPECT_EQ(count(section(html, "coverage"), "sphere-map density"), 1);
  EXPECT_GE(count(errors, "class=\"highlight mark\""), 10);
  // The figures of the model are the solver's, over every reading, to the page's last digit.
  const solver::FitResult& r = report.fit.result;
  EXPECT_EQ(r.fit_set.after.n + r.test_set->after.n, static_cast<int>(kReadings));
  const std::string verdict = section(html, "verdict");
  for (const double v : {r.fit_set.before.rms, r.fit_set.after.rms, r.fit_set.after.max_abs,
                         r.test_set->after.rms, r.cross_validation->after.rms})
    EXPECT_NE(verdict.find("<td class=\"num\">" + one_decimal(v) + "</td>"), std::string::npos)
        << one_decimal(v);
  EXPECT_NE(verdict.find("<td class=\"num\">" + std::to_string(r.fit_set.after.n) + "</td>"),
            std::string::npos);
  for (const auto* e : {&r.fit_set.before, &r.fit_set.after, &r.test_set->after})
    for (const double v : {e->min, e->max, e->mean, e->rms, e->max_abs})
      EXPECT_NE(errors.find("<td class=\"num\">" + one_decimal(v) + "</td>"), std::string::npos)
          << one_decimal(v);
  // The worst reading, then one page of rows, and the way to the rest.
  std::size_t worst = 0;
  for (std::size_t i = 0; i < r.readings.size(); ++i)
    if (std::abs(r.readings[i].after_nT) > std::abs(r.readings[worst].after_nT)) worst = i;
  const auto worst_table = errors.find("class=\"worst-readings\"");
  ASSERT_NE(worst_table, std::string::npos);
  EXPECT_NE(errors.find("<td>" + r.readings[worst].label + "</td>", worst_table),
            std::string::npos);
  EXPECT_NE(errors.find("Readings 1 to 50 of 100000"), std::string::npos);
  EXPECT_NE(errors.find("--offset 50 --limit 50"), std::string::npos);
}

TEST_F(LargeReport, ListsThePageOfReadingsItIsAskedFor) {
  const Report report = fitted();
  ReadingPage page;
  page.offset = 99990;
  page.limit = 20;
  page.link = "/sessions/1?fit=1&";
  const std::string errors =
      section(render_report_sections(report, store_, std::nullopt, "test", page), "errors");
  EXPECT_NE(errors.find("Readings 99991 to 100000 of 100000"), std::string::npos);
  EXPECT_NE(errors.find("<td>g99999</td>"), std::string::npos);
  EXPECT_EQ(errors.find("<td>g99989</td>"), std::string::npos);
  EXPECT_NE(errors.find("href=\"/sessions/1?fit=1&amp;reading_offset=99970&amp;reading_limit=20"),
            std::string::npos);
  EXPECT_EQ(errors.find(">next<"), std::string::npos);
}

}  // namespace
}  // namespace rig::app::testing
