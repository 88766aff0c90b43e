// The report's figures and tables at any size (issue 25): past kMaxMarks readings a figure is
// a density plot (plot/density.h) with the worst readings by |after error| drawn as points and
// named in its legend, and a table lists the worst and one page of rows with the way to the
// rest. The figures of the model (summaries, parameters) are the solver's, over every reading;
// only what is drawn and listed is bounded. The grids are filled by report_readings.cpp, a
// block of readings at a time. Private to rig/app.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/plot/density.h"
#include "rig/solver/fit.h"

namespace rig::app::internal {

// Points a figure draws one by one; beyond, it draws their density.
inline constexpr std::size_t kMaxMarks = 2000;
// The worst readings a density plot draws and names.
inline constexpr std::size_t kWorstDrawn = 10;
// Rows of a long table: the worst, and one page.
inline constexpr std::size_t kTableRows = 50;

// A reading with its number in the fit's order (from 0) and the field it measured.
struct NumberedReading {
  std::size_t index = 0;
  solver::ReadingResult reading;
  std::optional<solver::Vec3> direction;
};

// Whether reading a is worse than b by |after error| (the earlier of equal ones first).
bool worse(std::size_t a, const solver::ReadingResult& x, std::size_t b,
           const solver::ReadingResult& y);

// The `n` readings of `set` (of any set when empty) with the largest finite |after error|,
// worst first, offered one at a time: a heap of n.
class WorstReadings {
 public:
  WorstReadings(std::size_t n, std::optional<solver::ReadingSet> set) : n_(n), set_(set) {}
  void offer(std::size_t index, const solver::ReadingResult& x,
             const std::optional<solver::Vec3>& direction);
  std::vector<NumberedReading> worst_first() const;

 private:
  std::size_t n_;
  std::optional<solver::ReadingSet> set_;
  std::vector<NumberedReading> heap_;  // its front the least bad
};

// The range of finite values seen, [0, 0] when none was.
struct ValueRange {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void add(double v);
  std::pair<double, double> get() const;
};

// The errors of the readings of `set` (before or after compensation) against their number in
// the fit's order, `n` readings in `errors` (the range of those drawn), as a density plot with
// its `worst` (of the set) drawn: its grid still empty.
plot::DensityChart error_density(solver::ReadingSet set, bool after, std::size_t n,
                                 const ValueRange& errors,
                                 const std::vector<NumberedReading>& worst);
// The vector residuals F^ - F of every axis against the reading's number, pooled.
plot::DensityChart residual_density(std::size_t n, const ValueRange& residuals,
                                    const std::vector<NumberedReading>& worst);
// The worst readings' names on the coverage density of the measured directions.
void name_worst(plot::SphereDensity* map, const std::vector<NumberedReading>& worst);

// `text` cut to at most `bytes` bytes at a character boundary, with an ellipsis when cut.
std::string shortened(const std::string& text, std::size_t bytes);

}  // namespace rig::app::internal
