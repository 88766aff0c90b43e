// The report's figures and tables at any size (issue 25): past kMaxMarks readings a figure is
// a density plot (plot/density.h) with the worst readings by |after error| drawn as points and
// named in its legend, and a table lists the worst and one page of rows with the way to the
// rest. The figures of the model (summaries, parameters) are the solver's, over every reading;
// only what is drawn and listed is bounded. Private to rig/app.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rig/solver/fit.h"

namespace rig::app::internal {

// Points a figure draws one by one; beyond, it draws their density.
inline constexpr std::size_t kMaxMarks = 2000;
// The worst readings a density plot draws and names.
inline constexpr std::size_t kWorstDrawn = 10;
// Rows of a long table: the worst, and one page.
inline constexpr std::size_t kTableRows = 50;

// The indices of the `n` readings of `set` (of any set when empty) with the largest
// |after error|, worst first (the earlier of equal ones first): one pass, a heap of n.
std::vector<std::size_t> worst_readings(const std::vector<solver::ReadingResult>& readings,
                                        std::size_t n,
                                        std::optional<solver::ReadingSet> set = std::nullopt);

// The errors of the readings of `set` (before or after compensation) against their number in
// the fit's order, as a density plot: its <svg>.
std::string error_density_svg(const solver::FitResult& r, solver::ReadingSet set, bool after);
// The vector residuals F^ - F of every axis against the reading's number, pooled.
std::string residual_density_svg(const solver::FitResult& r);
// The measured directions (one per reading, as PageData::directions) on the sphere map.
std::string coverage_density_svg(const solver::FitResult& r,
                                 const std::vector<std::optional<solver::Vec3>>& directions);

// `text` cut to at most `bytes` bytes at a character boundary, with an ellipsis when cut.
std::string shortened(const std::string& text, std::size_t bytes);

}  // namespace rig::app::internal
