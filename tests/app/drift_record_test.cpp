// What a fit did about the drift, stored with it (issue 28, items 4 and 5): the correction's
// name and figures, and the same fit without the correction, read back from the store by the
// report, the exports and the certificate.
#include <gtest/gtest.h>

#include <memory>

#include "app_test_util.h"
#include "drift_run.h"
#include "rig/app/fit/fit_request.h"
#include "rig/db/fit_json.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

// One drifting paired run for every test here: a strong walk, so that the correction matters.
class DriftRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    store_ = new db::Store(open_store(*dir_ / "rig.db", StoreAccess::kCreate));
    drivers::LabDriftOptions drift;
    drift.walk_nt_per_sqrt_min = 20.0;
    session_ = run_with_reference(*store_, "paper", drift);
  }
  static void TearDownTestSuite() {
    delete store_;
    delete dir_;
  }

  static Report fit(DriftChoice drift) {
    FitRequest request;
    request.drift = drift;
    return fit_and_store(*store_, session_, request);
  }
  static solver::FitResult stored(const Report& report) {
    return store_->fit(session_, report.fit.id).result;
  }

  static TempDir* dir_;
  static db::Store* store_;
  static int64_t session_;
};
TempDir* DriftRecord::dir_ = nullptr;
db::Store* DriftRecord::store_ = nullptr;
int64_t DriftRecord::session_ = 0;

TEST_F(DriftRecord, ACorrectedFitStoresTheCorrectionAndTheFitWithoutIt) {
  const solver::FitResult r = stored(fit(DriftChoice::kDefault));
  ASSERT_TRUE(r.drift);
  EXPECT_EQ(r.drift->correction, "reference");
  EXPECT_TRUE(r.drift->reference_logged);
  EXPECT_GT(r.drift->moved_nT, 5.0);
  ASSERT_TRUE(r.drift->reference_noise_nT && r.drift->correction_sigma_nT);
  // On this walk the smoother may put all of the track's variance in the walk (noise 0); what
  // remains in a corrected reading is the walk's estimate between samples, never 0.
  EXPECT_GE(*r.drift->reference_noise_nT, 0.0);
  EXPECT_GT(*r.drift->correction_sigma_nT, 0.0);
  EXPECT_EQ(r.drift->without_reference, 0);
  // The same as `rig fit --drift none` makes, to the bit.
  const solver::FitResult none = stored(fit(DriftChoice::kNone));
  ASSERT_TRUE(r.drift->uncorrected_fit_set && r.drift->uncorrected_test_set && none.test_set);
  EXPECT_EQ(r.drift->uncorrected_fit_set->after.rms, none.fit_set.after.rms);
  EXPECT_EQ(r.drift->uncorrected_test_set->after.rms, none.test_set->after.rms);
  EXPECT_GT(r.drift->uncorrected_test_set->after.rms, r.test_set->after.rms);
}

TEST_F(DriftRecord, AnUncorrectedFitStoresThatNoneWasApplied) {
  const solver::FitResult r = stored(fit(DriftChoice::kNone));
  ASSERT_TRUE(r.drift);
  EXPECT_EQ(r.drift->correction, "none");
  EXPECT_TRUE(r.drift->reference_logged);
  EXPECT_GT(r.drift->moved_nT, 5.0);
  EXPECT_FALSE(r.drift->correction_sigma_nT);
  EXPECT_FALSE(r.drift->uncorrected_fit_set);
}

// A fit stored before the record (no "drift" key) reads without one; a record reads back whole.
TEST_F(DriftRecord, TheRecordRoundTripsAndAnOlderFitReadsWithout) {
  const solver::FitResult r = stored(fit(DriftChoice::kDefault));
  nlohmann::json j = db::to_json(r, false);
  const solver::FitResult again = db::fit_result_from_json(j);
  ASSERT_TRUE(again.drift);
  EXPECT_EQ(db::to_json(again, false).dump(), j.dump());
  j.erase("drift");
  EXPECT_FALSE(db::fit_result_from_json(j).drift);
}

}  // namespace
}  // namespace rig::app::testing
