#include "review/report_readings.h"

#include <algorithm>
#include <stdexcept>

namespace rig::app::internal {
namespace {

using solver::ReadingResult;
using solver::ReadingSet;

// What the first pass keeps beside the figures' result.
struct FirstPass {
  ValueRange fit_before, fit_after, test_after, residual;
  WorstReadings worst{kTableRows, std::nullopt};
  WorstReadings worst_fit{kWorstDrawn, ReadingSet::kFit};
  WorstReadings worst_test{kWorstDrawn, ReadingSet::kTest};
};

void first_pass(std::size_t index, const ReadingResult& x,
                const std::optional<solver::Vec3>& direction, const ReadingPage& page,
                FirstPass* pass, ReportReadings* out) {
  out->n = index + 1;
  out->cv |= x.cv_after_nT.has_value();
  out->test |= x.set == ReadingSet::kTest;
  out->residuals |= x.vector_residual_nT.has_value();
  out->directions |= direction.has_value();
  if (index < kMaxMarks) {
    out->all.push_back(x);
    out->all_directions.push_back(direction);
  } else if (index == kMaxMarks) {  // too many to draw one by one
    out->all = {};
    out->all_directions = {};
  }
  if (x.set == ReadingSet::kFit) {
    pass->fit_before.add(x.before_nT);
    pass->fit_after.add(x.after_nT);
  } else {
    pass->test_after.add(x.after_nT);
  }
  if (const auto& v = x.vector_residual_nT)
    for (int a = 0; a < 3; ++a) pass->residual.add((*v)(a));
  pass->worst.offer(index, x, direction);
  pass->worst_fit.offer(index, x, direction);
  pass->worst_test.offer(index, x, direction);
  const auto offset = static_cast<std::size_t>(std::max<int64_t>(0, page.offset));
  const auto limit = static_cast<std::size_t>(std::max<int64_t>(0, page.limit));
  if (index >= offset && index - offset < limit) out->page.push_back({index, x, direction});
  if (direction) out->coverage.add({direction->x(), direction->y(), direction->z()});
}

// The same readings again into the grids whose ranges the first pass found.
void second_pass(std::size_t index, const ReadingResult& x, ReportReadings* out) {
  const auto at = static_cast<double>(index);
  if (x.set == ReadingSet::kFit) {
    out->fit_before.grid.add({at, x.before_nT});
    out->fit_after.grid.add({at, x.after_nT});
  } else {
    out->test_after.grid.add({at, x.after_nT});
  }
  if (const auto& v = x.vector_residual_nT)
    for (int a = 0; a < 3; ++a) out->residual.grid.add({at, (*v)(a)});
}

}  // namespace

void draw_densities(ReportReadings* out) {
  const std::vector<NumberedReading> drawn(
      out->worst.begin(), out->worst.begin() + std::min(kWorstDrawn, out->worst.size()));
  out->fit_before =
      error_density(ReadingSet::kFit, false, out->n, out->fit_before_range, out->worst_fit);
  out->fit_after =
      error_density(ReadingSet::kFit, true, out->n, out->fit_after_range, out->worst_fit);
  out->test_after =
      error_density(ReadingSet::kTest, true, out->n, out->test_after_range, out->worst_test);
  out->residual = residual_density(out->n, out->residual_range, drawn);
  name_worst(&out->coverage, drawn);
}

namespace {

// The first pass's findings kept, and the densities drawn, before the second pass bins.
bool end_first_pass(FirstPass& pass, ReportReadings* out) {
  out->worst = pass.worst.worst_first();
  if (out->n <= kMaxMarks) return false;
  out->fit_before_range = pass.fit_before, out->fit_after_range = pass.fit_after;
  out->test_after_range = pass.test_after, out->residual_range = pass.residual;
  out->worst_fit = pass.worst_fit.worst_first(), out->worst_test = pass.worst_test.worst_first();
  draw_densities(out);
  return true;
}

}  // namespace

ReportReadings read_report_readings(const Report& report, const db::Store& store,
                                    const ReadingPage& page, const DirectionOf& direction_of,
                                    const std::stop_token& stop,
                                    std::span<const ReadingResult> again) {
  ReportReadings out;
  FirstPass pass;
  visit_report_readings(report, &store, stop, [&](std::size_t first, auto readings, auto pairs) {
    for (std::size_t k = 0; k < readings.size(); ++k)
      first_pass(first + k, readings[k],
                 direction_of(readings[k], pairs.empty() ? nullptr : &pairs[k]), page, &pass, &out);
    return true;
  });
  if (!end_first_pass(pass, &out)) return out;
  if (again.size() == out.n) {
    for (std::size_t i = 0; i < again.size(); ++i) second_pass(i, again[i], &out);
    return out;
  }
  visit_report_readings(report, &store, stop, [&](std::size_t first, auto readings, auto) {
    for (std::size_t k = 0; k < readings.size(); ++k) second_pass(first + k, readings[k], &out);
    return true;
  });
  return out;
}

ReportReadings read_report_readings(std::span<const ReadingResult> readings,
                                    const Eigen::Map<const Eigen::Matrix3Xd>& measured_nT,
                                    const ReadingPage& page) {
  if (static_cast<std::size_t>(measured_nT.cols()) != readings.size())
    throw std::logic_error("read_report_readings: a measured field for each reading");
  ReportReadings out;
  FirstPass pass;
  for (std::size_t i = 0; i < readings.size(); ++i)
    first_pass(i, readings[i], solver::Vec3(measured_nT.col(static_cast<Eigen::Index>(i))), page,
               &pass, &out);
  if (!end_first_pass(pass, &out)) return out;
  for (std::size_t i = 0; i < readings.size(); ++i) second_pass(i, readings[i], &out);
  return out;
}

}  // namespace rig::app::internal
