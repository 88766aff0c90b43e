// A batch's review (issue 29): one row per sensor, outliers across the batch, the batch-wide
// acceptance and the export of one file per sensor, named by serial.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "rig/app/export/batch_export.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fits.h"
#include "rig/app/fit/session_fit.h"
#include "rig/app/review/batch.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

class BatchReview : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* serials[] = {"SN-1", "SN/2", "SN-3", "SN-4"};
    std::vector<db::BatchMember> members;
    for (int i = 0; i < 4; ++i) {
      const int64_t s = import_paper(store_);
      store_.set_sensor(s, serials[i], "t");
      members.push_back({"slot" + std::to_string(i + 1), s});
      sessions_.push_back(s);
    }
    batch_ = store_.create_batch(members, "rig-a");
  }
  int64_t fit(int64_t session) {
    return fit_and_store(store_, session, fit_request({}, store_.session(session))).fit.id;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_ / "rig.db", StoreAccess::kCreate);
  std::vector<int64_t> sessions_;
  int64_t batch_ = 0;
};

TEST_F(BatchReview, OneRowPerSensorAndTheSensorFarFromItsSiblingsIsAnOutlier) {
  for (int i = 0; i < 3; ++i) fit(sessions_[static_cast<size_t>(i)]);
  // The fourth sensor's offset 500 nT away from the others' (the same readings otherwise).
  db::FitRecord far = store_.fit(sessions_[0]);
  far.result.b.x() += 500.0;
  store_.add_fit(sessions_[3], far.options, far.result);

  const BatchView view = batch_view(store_, batch_);
  ASSERT_EQ(view.rows.size(), 4u);
  EXPECT_EQ(view.rows[1].slot, "slot2");
  EXPECT_EQ(view.rows[1].serial, "SN/2");
  for (int i = 0; i < 3; ++i) {
    const BatchRow& r = view.rows[static_cast<size_t>(i)];
    EXPECT_EQ(r.verdict, "candidate");
    ASSERT_TRUE(r.after_rms_nT);
    EXPECT_TRUE(r.outliers.empty()) << r.slot;
  }
  ASSERT_EQ(view.rows[3].outliers.size(), 1u);
  EXPECT_NE(view.rows[3].outliers[0].find("b_x"), std::string::npos) << view.rows[3].outliers[0];
  const nlohmann::json json = batch_json(view);
  EXPECT_EQ(json["batch"], batch_);
  EXPECT_EQ(json["sensors"][3]["outliers"].size(), 1u);
  EXPECT_EQ(json["sensors"][0]["fit"]["standing"], "candidate");
}

TEST_F(BatchReview, AcceptingTheBatchAcceptsEveryCandidateThatPassedAndListsTheRest) {
  fit(sessions_[0]);
  fit(sessions_[1]);
  FitRequest strict = fit_request({}, store_.session(sessions_[2]));
  strict.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT
  fit_and_store(store_, sessions_[2], strict);
  // sessions_[3]: no fit
  const BatchAcceptance done = accept_batch(store_, batch_, "ana");
  ASSERT_EQ(done.accepted.size(), 2u);
  EXPECT_EQ(store_.fit_heads(sessions_[0]).accepted->accepted_by, "ana");
  ASSERT_EQ(done.left.size(), 2u);
  EXPECT_NE(done.left[0].find("slot3 (SN-3) session"), std::string::npos) << done.left[0];
  EXPECT_NE(done.left[0].find("rejected"), std::string::npos) << done.left[0];
  EXPECT_NE(done.left[1].find("no fit"), std::string::npos) << done.left[1];
  EXPECT_FALSE(store_.fit_heads(sessions_[2]).accepted);
}

TEST_F(BatchReview, TheExportWritesOneFilePerSensorNamedBySerialOrNone) {
  for (const int64_t s : sessions_) fit(s);
  ExportRequest request;
  request.format = "csv";  // a firmware format: the accepted fit only
  const ExportPlan plan = plan_export(request);
  accept_fit(store_, sessions_[0], store_.fit_heads(sessions_[0]).latest->id, "ana", false);
  try {
    make_batch_export(store_, batch_, request, plan);
    ADD_FAILURE() << "exported a batch with unaccepted fits";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slot2 session"), std::string::npos) << e.what();
  }
  accept_batch(store_, batch_, "ana");
  const auto files = make_batch_export(store_, batch_, request, plan);
  ASSERT_EQ(files.size(), 4u);
  const auto written = write_batch_export(dir_ / "out", files, {});
  for (std::size_t i = 0; i < 4; ++i) {
    // Each the file its session alone gives, under a name that starts with its serial.
    const ExportFile alone = make_export(store_, sessions_[i], request, plan);
    EXPECT_EQ(files[i].text, alone.text);
    std::ifstream in(written[i], std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, alone.text);
    EXPECT_EQ(written[i].parent_path(), dir_ / "out");
  }
  EXPECT_EQ(written[1].filename().string().rfind("SN_2-session-", 0), 0u) << written[1];
  EXPECT_EQ(written[0].filename().string().rfind("SN-1-session-", 0), 0u) << written[0];
}

}  // namespace
}  // namespace rig::app::testing
