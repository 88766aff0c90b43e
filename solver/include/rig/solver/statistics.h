// Summary statistics of total-field errors, the paper's figure of merit (Table 2).
#pragma once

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

}  // namespace rig::solver
