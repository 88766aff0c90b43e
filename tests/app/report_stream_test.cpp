// The JSON report streamed (issue 25): the same document as report_json, byte for byte as the
// command line printed it, on the databases rig wrote at schemas v4, v5 and v8 and on 10^5
// readings; every number and label as nlohmann dumps it (the readings are written without it);
// a sink that refuses a piece and a stop asked for end the writing.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "app_test_util.h"
#include "rig/app/common/cancel.h"
#include "rig/app/review/report.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

std::string streamed(const Report& report) {
  std::string text;
  EXPECT_TRUE(write_report_json(report, [&text](std::string_view piece) {
    text += piece;
    return true;
  }));
  return text;
}

// Every fit of every session of `store`, streamed and as a DOM.
int expect_every_fit_streams_as_its_document(const db::Store& store) {
  int compared = 0;
  for (const auto& session : store.sessions())
    for (const auto& fit : store.fits(session.id)) {
      const Report report{session, fit};
      const std::string text = streamed(report);
      const nlohmann::json document = report_json(report);
      EXPECT_EQ(nlohmann::json::parse(text), document) << "session " << session.id;
      EXPECT_EQ(text, document.dump(2) + "\n") << "session " << session.id;
      ++compared;
    }
  return compared;
}

class ReportStream : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(ReportStream, IsTheDocumentOfEveryFitOfTheV4V5AndV8Databases) {
  for (const std::string& name : kSchemaFixtures) {
    const db::Store store = copied_fixture(dir_.path(), name);
    EXPECT_GT(expect_every_fit_streams_as_its_document(store), 0) << name << " has no fit";
  }
}

TEST_F(ReportStream, IsTheDocumentOfAFitOfAHundredThousandReadings) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const int64_t id = import_generated(store, 100000);
  ASSERT_EQ(store.fit(id).result.readings.size(), 100000u);
  EXPECT_EQ(expect_every_fit_streams_as_its_document(store), 1);
}

// Readings whose numbers are `values` (each in every member a number goes in, the optional
// ones left empty in turn), labelled in turn by `labels`.
Report report_of(const std::vector<double>& values, const std::vector<std::string>& labels) {
  Report report;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    solver::ReadingResult r;
    r.label = labels[i % labels.size()];
    r.set = i % 3 ? solver::ReadingSet::kFit : solver::ReadingSet::kTest;
    r.before_nT = v;
    r.after_nT = -v;
    if (i % 4 != 1) r.cv_after_nT = v;
    if (i % 5 != 2) r.vector_residual_nT = solver::Vec3(v, -v, 1 / v);
    r.outlier = i % 2;
    report.fit.result.readings.push_back(r);
  }
  return report;
}

TEST_F(ReportStream, WritesEveryNumberAndLabelAsNlohmannDumpsThem) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {
      0.0, -0.0, 1e-5, 1e-4, 1.5e-5, 1e-7, 0.001, 0.1, 1.0, -1.5, 100.0, 123.456, 999999999999999.0,
      1e15, 1e16, 9999999999999998.0, 1e21, 1e22, 123456789012345680000.0,
      // Grisu2's digits, not the shortest (std::to_chars writes 1e+23 and 0.952634763626587)
      1e23, 0.9526347636265869, -8.481620698703041e18, std::numeric_limits<double>::denorm_min(),
      2.225e-310,  // subnormals
      std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(), std::numeric_limits<double>::quiet_NaN(), kInf, -kInf};
  std::mt19937_64 bits(25);  // and 20 000 doubles of any bits
  while (values.size() < 20000) {
    const uint64_t b = bits();
    double v;
    std::memcpy(&v, &b, sizeof v);
    values.push_back(v);
  }
  const std::vector<std::string> labels = {"r00001",
                                           "",
                                           "a \"quoted\" one",
                                           "back\\slash",
                                           "tab\tnew\nline\r",
                                           "\x01\x1f\x7f",
                                           "Z\xc3\xbcrich \xe6\x97\xa5 \xf0\x9f\xa7\xad",
                                           "</script>"};
  const Report report = report_of(values, labels);
  EXPECT_EQ(streamed(report), report_json(report).dump(2) + "\n");
  // Not UTF-8: refused as nlohmann refuses it.
  const Report bad = report_of({1.0}, {"\xff\xfe"});
  EXPECT_THROW(report_json(bad).dump(2), nlohmann::json::type_error);
  EXPECT_THROW(streamed(bad), nlohmann::json::type_error);
}

TEST_F(ReportStream, StopsWhenTheSinkRefusesAndWhenAStopIsAsked) {
  db::Store store = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  const Report report = load_report(store, import_generated(store, 20000));
  int pieces = 0;
  EXPECT_FALSE(write_report_json(report, [&pieces](std::string_view) { return ++pieces < 2; }));
  EXPECT_EQ(pieces, 2) << "nothing more written after a refusal";
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(write_report_json(
                   report, [](std::string_view) { return true; }, stop.get_token()),
               Cancelled);
}

}  // namespace
}  // namespace rig::app::testing
