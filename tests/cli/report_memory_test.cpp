// Issue 25: the text report (`rig report`, its default format) reads a fit's readings through
// the store's visit, a block at a time, as the JSON and HTML reports do: it read the whole fit
// (every pair and every per-reading result, about 345 bytes a reading), for a table
// that shows 1000 rows by default.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

TEST_F(RigCommand, TextReportHoldsNoReadingOfTheFitWhole) {
#if RIG_UNDER_ASAN
  GTEST_SKIP() << "under AddressSanitizer the peak RSS is its shadow memory and quarantine";
#endif
  constexpr int kReadings = 300000;
  const auto file = dir_ / "large.csv";
  write_spiral_csv(file, kReadings);
  ASSERT_EQ(rig({"import", file.string()}).status, 0);
  ASSERT_EQ(rig({"fit", "1", "--no-cross-validation"}).status, 0);
  ASSERT_EQ(rig({"import", kData + "/paper-table1.csv"}).status, 0);
  ASSERT_EQ(rig({"fit", "2"}).status, 0);
  ProcessResult r;
  // What a report costs beyond the readings: the binary, SQLite's cache, the paper's 8 readings.
  const long base_kib = peak_rss_kib({kRig, "--db", db_path(), "report", "2"}, &r);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::vector<std::string>& rows :
       {std::vector<std::string>{}, std::vector<std::string>{"--all-readings"}}) {
    std::vector<std::string> argv{kRig, "--db", db_path(), "report", "1"};
    argv.insert(argv.end(), rows.begin(), rows.end());
    const long peak_kib = peak_rss_kib(argv, &r);
    ASSERT_EQ(r.status, 0) << r.err;
    const double bytes_per_reading = 1024.0 * static_cast<double>(peak_kib - base_kib) / kReadings;
    // Today a few blocks of 1024 readings and 1000 rows of text: under 10 bytes a reading at
    // 3 x 10^5; the fit read whole was about 345.
    EXPECT_LT(bytes_per_reading, 30)
        << "peak " << peak_kib << " KiB, " << base_kib << " KiB for 8 readings";
    std::printf("text report of %d readings%s: peak %ld KiB, %.1f bytes a reading beyond %ld KiB\n",
                kReadings, rows.empty() ? "" : " (every row)", peak_kib, bytes_per_reading,
                base_kib);
  }
}

TEST_F(RigCommand, TextReportRowsAreTheReadingsOfTheJsonReport) {
  constexpr int kReadings = 5000;  // beyond a block of the store's visit (1024)
  const auto file = dir_ / "spiral.csv";
  write_spiral_csv(file, kReadings);
  ASSERT_EQ(rig({"import", file.string()}).status, 0);
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const nlohmann::json report = rig_json({"report", "1"});
  const auto& readings = report.at("result").at("readings");
  ASSERT_EQ(readings.size(), static_cast<std::size_t>(kReadings));
  const ProcessResult r = rig({"report", "1", "--offset", "2046", "--limit", "4"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (std::size_t i = 2046; i < 2050; ++i) {  // across the second block's end
    const auto& x = readings[i];
    char before[32], after[32];
    std::snprintf(before, sizeof before, "%.1f", x.at("before_nT").get<double>());
    std::snprintf(after, sizeof after, "%.1f", x.at("after_nT").get<double>());
    const std::string label = x.at("label").get<std::string>();
    const auto at = r.out.find("\n" + label + " ");
    ASSERT_NE(at, std::string::npos) << label << " not in\n" << r.out;
    const std::string row = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
    EXPECT_NE(row.find(std::string(" ") + before + " "), std::string::npos) << row;
    EXPECT_NE(row.find(std::string(" ") + after + " "), std::string::npos) << row;
  }
  for (const std::size_t i : {std::size_t{2045}, std::size_t{2050}})  // either side of the page
    EXPECT_EQ(r.out.find("\n" + readings[i].at("label").get<std::string>() + " "),
              std::string::npos)
        << r.out;
  EXPECT_NE(r.out.find("readings 2047 to 2050 of 5000 shown"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace rig::testing
