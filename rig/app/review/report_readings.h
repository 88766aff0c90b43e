// A fit's per-reading results as the HTML report draws and lists them (issue 25), read block
// by block (visit_report_readings) into bounded state: every reading while there are few
// enough to draw one by one, else density grids, a heap of the worst and the page's rows.
// Private to rig/app.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include "review/report_density.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"
#include "rig/plot/density.h"

namespace rig::app::internal {

// The field a reading measured (PageData::direction_of): from its pair when the store gives
// it, else looked up by label.
using DirectionOf = std::function<std::optional<solver::Vec3>(const solver::ReadingResult&,
                                                              const solver::ReadingPair* pair)>;

struct ReportReadings {
  std::size_t n = 0;
  bool cv = false;         // some reading has a cross-validated error
  bool test = false;       // some reading is of the test set
  bool residuals = false;  // some reading has a vector residual
  bool directions = false;
  // Every reading and its direction, when there are at most kMaxMarks (else empty).
  std::vector<solver::ReadingResult> all;
  std::vector<std::optional<solver::Vec3>> all_directions;
  std::vector<NumberedReading> worst;  // the kTableRows worst by |after|, worst first
  std::vector<NumberedReading> page;   // the rows of the page asked for, in order
  // Past kMaxMarks readings, the figures as densities with their worst drawn.
  plot::DensityChart fit_before, fit_after, test_after, residual;
  plot::SphereDensity coverage;
  // What the first pass found that the densities are drawn from (their ranges, each set's
  // kWorstDrawn worst), kept for the fit's summary (report_summary.h).
  ValueRange fit_before_range, fit_after_range, test_after_range, residual_range;
  std::vector<NumberedReading> worst_fit, worst_test;
};

// Past kMaxMarks readings, the density charts drawn from the first pass's ranges and worst
// readings, their grids still empty (the coverage's holds the first pass's directions).
void draw_densities(ReportReadings* out);

// Reads the report's readings once, and a second time past kMaxMarks to bin them in the
// ranges the first found: from `again` when given (the same readings in memory, as a fit just
// made has them), else from the store. Throws Cancelled between blocks once `stop` is requested.
ReportReadings read_report_readings(const Report& report, const db::Store& store,
                                    const ReadingPage& page, const DirectionOf& direction_of,
                                    const std::stop_token& stop,
                                    std::span<const solver::ReadingResult> again = {});

// The same from a fit's readings in memory and the field each measured (column i, reading i:
// the pairs a fit just made was made from), as the store would give them for an import whose
// fit keeps its pairs (PageData::fields_from_pairs): neither pass reads the store.
ReportReadings read_report_readings(std::span<const solver::ReadingResult> readings,
                                    const Eigen::Map<const Eigen::Matrix3Xd>& measured_nT,
                                    const ReadingPage& page);

}  // namespace rig::app::internal
