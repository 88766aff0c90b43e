// The batch's fit goal (issue 29): each sensor's fit from a batch equals the fit of a run with
// that sensor alone on the same seeded truth, within their combined standard errors, and its
// statistics are those of its own noise, not the batch's.
#include <gtest/gtest.h>

#include <cmath>

#include "batch_engine_fixture.h"
#include "rig/solver/fit.h"

namespace rig::testing {
namespace {

class BatchFit : public BatchEngine {
 protected:
  // A fresh simulator (the same seed, so the same truths) serving three sensors, and one run
  // of paper.toml reading `slots`; each slot's fit.
  std::vector<solver::FitResult> fits_of(const std::vector<std::size_t>& slots) {
    start_batch(3);
    const Batch b = prepare_batch("paper.toml", slots);
    procedures::StopRequest stop;
    const auto outcome = run_batch(b, stop);
    EXPECT_EQ(outcome.status, db::SessionStatus::kCompleted) << outcome.reason;
    std::vector<solver::FitResult> out;
    for (const int64_t s : b.sessions)
      out.push_back(solver::fit(store_.reading_pairs(s), b.procedure.fit));
    return out;
  }
};

TEST_F(BatchFit, EachSensorsFitEqualsItsFitAloneWithinTheCombinedStandardErrors) {
  const auto batch = fits_of({0, 1, 2});
  ASSERT_EQ(batch.size(), 3u);
  for (std::size_t slot = 0; slot < 3; ++slot) {
    const auto alone = fits_of({slot});
    ASSERT_EQ(alone.size(), 1u);
    const solver::FitResult& with = batch[slot];
    const solver::FitResult& own = alone.front();
    ASSERT_EQ(with.parameters.size(), own.parameters.size());
    for (std::size_t k = 0; k < own.parameters.size(); ++k) {
      const solver::Parameter& p = with.parameters[k];
      const solver::Parameter& q = own.parameters[k];
      const double combined = std::hypot(p.std_error, q.std_error);
      ASSERT_GT(combined, 0.0) << p.name;
      // 6 combined sigmas: the standard errors of 8 fit attitudes are themselves uncertain and
      // the 36 comparisons correlated (4 failed once in a loaded full ctest run), while a
      // sibling's readings (offsets tens of nT apart, b's combined sigma about 2 nT) are far
      // outside: swapping two sensors' blocks fails this by up to 65 sigmas.
      EXPECT_LT(std::abs(p.value - q.value), 6.0 * combined)
          << "slot " << slot << " " << p.name << ": " << p.value << " in the batch, " << q.value
          << " alone, combined standard error " << combined;
    }
    // Its own noise: 1.5 nT a sample averaged over 10 leaves about 0.5 nT, alone or in the
    // batch (the two spread widely with 12 degrees of freedom, so no ratio is asserted); a
    // sibling's readings mixed in would leave tens of nT.
    EXPECT_LT(with.fit_set.after.rms, 1.5) << "slot " << slot;
    EXPECT_LT(own.fit_set.after.rms, 1.5) << "slot " << slot;
  }
}

}  // namespace
}  // namespace rig::testing
