// The JSON report streamed (issue 25): the same document as report_json, byte for byte as the
// command line printed it, on the databases rig wrote at schemas v4, v5 and v8 and on 10^5
// readings; a sink that refuses a piece and a stop asked for end the writing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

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
