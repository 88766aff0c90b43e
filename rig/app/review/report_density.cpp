#include "review/report_density.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>

#include "rig/plot/density.h"

namespace rig::app::internal {
namespace {

using solver::FitResult;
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

// The range of `value` over the readings it gives a value for.
template <typename Value>
std::pair<double, double> range_of(const std::vector<ReadingResult>& readings, const Value& value) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < readings.size(); ++i)
    for (const double v : value(i)) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (lo > hi) lo = hi = 0;
  return {lo, hi};
}

}  // namespace

std::string shortened(const std::string& text, std::size_t bytes) {
  if (text.size() <= bytes) return text;
  std::size_t end = bytes;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end) + "\xE2\x80\xA6";
}

std::vector<std::size_t> worst_readings(const std::vector<ReadingResult>& readings, std::size_t n,
                                        std::optional<ReadingSet> set) {
  // A min-heap of the n worst so far: its top is the least bad, replaced by a worse one.
  const auto better = [&](std::size_t a, std::size_t b) {
    const double ea = std::abs(readings[a].after_nT), eb = std::abs(readings[b].after_nT);
    return ea != eb ? ea > eb : a < b;  // a is worse than b, or as bad and earlier
  };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(better)> heap(better);
  for (std::size_t i = 0; i < readings.size() && n > 0; ++i) {
    if (set && readings[i].set != *set) continue;
    if (!std::isfinite(readings[i].after_nT)) continue;
    if (heap.size() < n) {
      heap.push(i);
    } else if (better(i, heap.top())) {
      heap.pop();
      heap.push(i);
    }
  }
  std::vector<std::size_t> worst;
  for (; !heap.empty(); heap.pop()) worst.push_back(heap.top());
  std::reverse(worst.begin(), worst.end());
  return worst;
}

std::string error_density_svg(const FitResult& r, ReadingSet set, bool after) {
  const auto& readings = r.readings;
  const auto error = [&](const ReadingResult& x) { return after ? x.after_nT : x.before_nT; };
  const auto in_set = [&](std::size_t i) {
    return readings[i].set == set ? std::vector<double>{error(readings[i])} : std::vector<double>{};
  };
  const auto [lo, hi] = range_of(readings, in_set);
  plot::DensityChart chart;
  chart.label = std::string("Total-field error ") + (after ? "after" : "before") +
                " compensation per reading, " + set_title(set) + ", density";
  chart.x_label = "reading (fit order)";
  chart.y_label = std::string("error ") + (after ? "after" : "before") + ", nT";
  chart.grid =
      plot::DensityGrid(0, static_cast<double>(readings.size() - 1), lo, hi, kColumns, kRows);
  for (std::size_t i = 0; i < readings.size(); ++i)
    if (readings[i].set == set) chart.grid.add({static_cast<double>(i), error(readings[i])});
  chart.highlights_title = "worst by |after|:";
  for (const std::size_t i : worst_readings(readings, kWorstDrawn, set))
    chart.highlights.push_back({worst_name(readings[i]),
                                {static_cast<double>(i), error(readings[i])},
                                readings[i].label + ": before " + nT(readings[i].before_nT) +
                                    ", after " + nT(readings[i].after_nT)});
  return plot::render_density(chart);
}

std::string residual_density_svg(const FitResult& r) {
  const auto& readings = r.readings;
  const auto axes = [&](std::size_t i) {
    const auto& v = readings[i].vector_residual_nT;
    return v ? std::vector<double>{v->x(), v->y(), v->z()} : std::vector<double>{};
  };
  const auto [lo, hi] = range_of(readings, axes);
  plot::DensityChart chart;
  chart.label = "Vector residual F^ \xE2\x88\x92 F per axis and reading, density";
  chart.x_label = "reading (fit order)";
  chart.y_label = "residual x, y, z, nT";
  chart.grid =
      plot::DensityGrid(0, static_cast<double>(readings.size() - 1), lo, hi, kColumns, kRows);
  for (std::size_t i = 0; i < readings.size(); ++i)
    for (const double v : axes(i)) chart.grid.add({static_cast<double>(i), v});
  chart.highlights_title = "worst by |after|:";
  for (const std::size_t i : worst_readings(readings, kWorstDrawn)) {
    const auto& v = readings[i].vector_residual_nT;
    if (!v) continue;
    int axis = 0;  // the residual's largest component is the one drawn
    v->cwiseAbs().maxCoeff(&axis);
    chart.highlights.push_back(
        {worst_name(readings[i]),
         {static_cast<double>(i), (*v)(axis)},
         readings[i].label + ": [" + nT(v->x()) + ", " + nT(v->y()) + ", " + nT(v->z()) + "]"});
  }
  return plot::render_density(chart);
}

std::string coverage_density_svg(const FitResult& r,
                                 const std::vector<std::optional<solver::Vec3>>& directions) {
  plot::SphereDensity map;
  map.label = "Field directions in the sensor frame, Lambert azimuthal equal-area, density";
  for (const auto& d : directions)
    if (d) map.add({d->x(), d->y(), d->z()});
  map.highlights_title = "worst by |after|:";
  for (const std::size_t i : worst_readings(r.readings, kWorstDrawn)) {
    if (!directions[i]) continue;
    const solver::Vec3& f = *directions[i];
    map.highlights.push_back({worst_name(r.readings[i]),
                              {f.x(), f.y(), f.z()},
                              r.readings[i].label + ": " + nT(r.readings[i].after_nT)});
  }
  map.width = 900;
  return plot::render_sphere_density(map);
}

}  // namespace rig::app::internal
