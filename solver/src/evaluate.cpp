// Before/after errors per reading and per set (the paper's Table 2 figures of merit).
#include "evaluate.h"

#include <algorithm>

#include "rig/solver/huge_pages.h"

namespace rig::solver::internal {

void evaluate_readings(const std::vector<ReadingPair>& readings, const Mat3& M, const Vec3& b,
                       FitResult* result) {
  ErrorAccumulator fit_before, fit_after, test_before, test_after;
  result->readings.clear();
  result->readings.reserve(readings.size());
  advise_huge_pages(result->readings.data(), result->readings.capacity() * sizeof(ReadingResult));
  for (const ReadingPair& reading : readings) {
    ReadingResult out;
    out.label = reading.label;
    out.set = reading.set;
    const Vec3 corrected = correct(M, b, reading.measured_nT);
    out.before_nT = reading.measured_nT.norm() - reading.reference_total_nT;
    out.after_nT = corrected.norm() - reading.reference_total_nT;
    if (reading.reference_nT) out.vector_residual_nT = corrected - *reading.reference_nT;
    const bool fit_set = reading.set == ReadingSet::kFit;
    (fit_set ? fit_before : test_before).add(out.before_nT);
    (fit_set ? fit_after : test_after).add(out.after_nT);
    result->readings.push_back(std::move(out));
  }
  result->fit_set = {fit_before.stats(), fit_after.stats()};
  if (test_before.stats().n > 0) {
    result->test_set = SetSummary{test_before.stats(), test_after.stats()};
  } else {
    result->test_set.reset();
  }
}

}  // namespace rig::solver::internal

namespace rig::solver {

std::vector<ReadingResult> evaluate(const std::vector<ReadingPair>& readings, const Mat3& M,
                                    const Vec3& b) {
  FitResult result;
  internal::evaluate_readings(readings, M, b, &result);
  return std::move(result.readings);
}

}  // namespace rig::solver
