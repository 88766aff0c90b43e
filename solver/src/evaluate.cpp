// Before/after errors per reading and per set (the paper's Table 2 figures of merit).
#include "evaluate.h"

#include <algorithm>

#include "rig/solver/huge_pages.h"

namespace rig::solver::internal {

void evaluate_readings(const ReadingColumns& readings, const Mat3& M, const Vec3& b,
                       FitResult* result) {
  ErrorAccumulator fit_before, fit_after, test_before, test_after;
  result->readings.clear();
  result->readings.reserve(readings.size());
  advise_huge_pages(result->readings.data(), result->readings.capacity() * sizeof(ReadingResult));
  const auto measured = readings.measured();
  const auto reference = readings.reference();
  const auto total = readings.reference_total();
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const Vec3 measured_nT = measured.col(k);
    ReadingResult out;
    out.label = std::string(readings.label(i));
    out.set = readings.set(i);
    const Vec3 corrected = correct(M, b, measured_nT);
    out.before_nT = measured_nT.norm() - total(k);
    out.after_nT = corrected.norm() - total(k);
    if (readings.has_reference_vector(i)) out.vector_residual_nT = corrected - reference.col(k);
    const bool fit_set = out.set == ReadingSet::kFit;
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
  internal::evaluate_readings(ReadingColumns(readings), M, b, &result);
  return std::move(result.readings);
}

}  // namespace rig::solver
