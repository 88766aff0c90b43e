// Summary statistics of total-field errors, the paper's figure of merit (Table 2).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

namespace rig::solver {

struct ErrorStats {
  int n = 0;
  double min = 0;
  double max = 0;
  double mean = 0;
  double rms = 0;
  double max_abs = 0;
};

// Before (|Fm| - |F|) and after (|F^| - |F|) compensation, over one set of readings.
struct SetSummary {
  ErrorStats before;
  ErrorStats after;
};

// n = 0 and all zeros for an empty span.
ErrorStats summarize(std::span<const double> errors_nT);

// The same figures gathered one error at a time, without keeping them: the same operations in
// the same order as summarize(), so the same bits (a fit of 10^6 readings kept four vectors of
// them, 32 bytes a reading of fresh pages).
class ErrorAccumulator {
 public:
  void add(double e) {
    min_ = n_ ? std::min(min_, e) : e;
    max_ = n_ ? std::max(max_, e) : e;
    sum_ += e;
    sum_squares_ += e * e;
    ++n_;
  }
  ErrorStats stats() const;

 private:
  std::size_t n_ = 0;
  double min_ = 0, max_ = 0, sum_ = 0, sum_squares_ = 0;
};

}  // namespace rig::solver
