#include "review/report_density.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rig::app::internal {
namespace {

using solver::ReadingResult;
using solver::ReadingSet;

constexpr int kColumns = 120;
constexpr int kRows = 40;

std::string nT(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.1f nT", v);
  return text;
}

std::string worst_name(const ReadingResult& x) {
  return shortened(x.label, 16) + ": " + nT(x.after_nT);
}

std::string set_title(ReadingSet set) { return std::string(solver::to_string(set)) + " set"; }

plot::DensityGrid reading_grid(std::size_t n, const ValueRange& values) {
  const auto [lo, hi] = values.get();
  return plot::DensityGrid(0, static_cast<double>(n - 1), lo, hi, kColumns, kRows);
}

}  // namespace

std::string shortened(const std::string& text, std::size_t bytes) {
  if (text.size() <= bytes) return text;
  std::size_t end = bytes;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end) + "\xE2\x80\xA6";
}

bool worse(std::size_t a, const ReadingResult& x, std::size_t b, const ReadingResult& y) {
  const double ea = std::abs(x.after_nT), eb = std::abs(y.after_nT);
  return ea != eb ? ea > eb : a < b;
}

void WorstReadings::offer(std::size_t index, const ReadingResult& x,
                          const std::optional<solver::Vec3>& direction) {
  if (n_ == 0 || (set_ && x.set != *set_) || !std::isfinite(x.after_nT)) return;
  // A min-heap of the n worst so far: its front is the least bad, replaced by a worse one.
  const auto order = [](const NumberedReading& a, const NumberedReading& b) {
    return worse(a.index, a.reading, b.index, b.reading);
  };
  if (heap_.size() == n_) {
    if (!worse(index, x, heap_.front().index, heap_.front().reading)) return;
    std::pop_heap(heap_.begin(), heap_.end(), order);
    heap_.pop_back();
  }
  heap_.push_back({index, x, direction});
  std::push_heap(heap_.begin(), heap_.end(), order);
}

std::vector<NumberedReading> WorstReadings::worst_first() const {
  std::vector<NumberedReading> worst = heap_;
  std::sort(worst.begin(), worst.end(), [](const NumberedReading& a, const NumberedReading& b) {
    return worse(a.index, a.reading, b.index, b.reading);
  });
  return worst;
}

void ValueRange::add(double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v), hi = std::max(hi, v);
}

std::pair<double, double> ValueRange::get() const {
  return lo > hi ? std::pair(0.0, 0.0) : std::pair(lo, hi);
}

plot::DensityChart error_density(ReadingSet set, bool after, std::size_t n,
                                 const ValueRange& errors,
                                 const std::vector<NumberedReading>& worst) {
  const auto error = [&](const ReadingResult& x) { return after ? x.after_nT : x.before_nT; };
  plot::DensityChart chart;
  chart.label = std::string("Total-field error ") + (after ? "after" : "before") +
                " compensation per reading, " + set_title(set) + ", density";
  chart.x_label = "reading (fit order)";
  chart.y_label = std::string("error ") + (after ? "after" : "before") + ", nT";
  chart.grid = reading_grid(n, errors);
  chart.highlights_title = "worst by |after|:";
  for (const auto& [i, x, direction] : worst)
    chart.highlights.push_back(
        {worst_name(x),
         {static_cast<double>(i), error(x)},
         x.label + ": before " + nT(x.before_nT) + ", after " + nT(x.after_nT)});
  return chart;
}

plot::DensityChart residual_density(std::size_t n, const ValueRange& residuals,
                                    const std::vector<NumberedReading>& worst) {
  plot::DensityChart chart;
  chart.label = "Vector residual F^ \xE2\x88\x92 F per axis and reading, density";
  chart.x_label = "reading (fit order)";
  chart.y_label = "residual x, y, z, nT";
  chart.grid = reading_grid(n, residuals);
  chart.highlights_title = "worst by |after|:";
  for (const auto& [i, x, direction] : worst) {
    const auto& v = x.vector_residual_nT;
    if (!v) continue;
    int axis = 0;  // the residual's largest component is the one drawn
    v->cwiseAbs().maxCoeff(&axis);
    chart.highlights.push_back(
        {worst_name(x),
         {static_cast<double>(i), (*v)(axis)},
         x.label + ": [" + nT(v->x()) + ", " + nT(v->y()) + ", " + nT(v->z()) + "]"});
  }
  return chart;
}

void name_worst(plot::SphereDensity* map, const std::vector<NumberedReading>& worst) {
  map->label = "Field directions in the sensor frame, Lambert azimuthal equal-area, density";
  map->highlights_title = "worst by |after|:";
  for (const auto& [i, x, direction] : worst) {
    if (!direction) continue;
    const solver::Vec3& f = *direction;
    map->highlights.push_back(
        {worst_name(x), {f.x(), f.y(), f.z()}, x.label + ": " + nT(x.after_nT)});
  }
  map->width = 900;
}

}  // namespace rig::app::internal
