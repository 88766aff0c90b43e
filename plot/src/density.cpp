#include "rig/plot/density.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "chart_frame.h"

namespace rig::plot {

namespace {
constexpr int kShades = 5;

// Shade k of kShades holds the counts up to max^(k / kShades): equal steps of log(count).
int shade(std::uint32_t count, std::uint32_t max_count) {
  if (count == 0) return 0;
  if (max_count <= 1) return kShades;
  const double level = std::log(static_cast<double>(count)) / std::log(max_count);
  return std::clamp(static_cast<int>(std::ceil(level * kShades)), 1, kShades);
}
}  // namespace

DensityGrid::DensityGrid(double x_lo, double x_hi, double y_lo, double y_hi, int columns, int rows)
    : x_lo_(x_lo),
      x_hi_(x_hi),
      y_lo_(y_lo),
      y_hi_(y_hi),
      columns_(std::max(1, columns)),
      rows_(std::max(1, rows)),
      counts_(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_), 0) {
  if (!(x_hi_ > x_lo_)) x_lo_ -= 0.5, x_hi_ = x_lo_ + 1;
  if (!(y_hi_ > y_lo_)) y_lo_ -= 0.5, y_hi_ = y_lo_ + 1;
}

void DensityGrid::add(Point p) {
  if (counts_.empty() || !std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (p.x < x_lo_ || p.x > x_hi_ || p.y < y_lo_ || p.y > y_hi_) return;
  // The upper bound belongs to the last cell.
  const int c =
      std::min(columns_ - 1, static_cast<int>((p.x - x_lo_) / (x_hi_ - x_lo_) * columns_));
  const int r = std::min(rows_ - 1, static_cast<int>((p.y - y_lo_) / (y_hi_ - y_lo_) * rows_));
  ++counts_[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) +
            static_cast<std::size_t>(c)];
  ++total_;
}

bool DensityGrid::restore_counts(std::vector<std::uint32_t> counts) {
  if (counts.size() != counts_.size()) return false;
  counts_ = std::move(counts);
  total_ = 0;
  for (const std::uint32_t c : counts_) total_ += c;
  return true;
}

std::uint32_t DensityGrid::count(int column, int row) const {
  return counts_[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) +
                 static_cast<std::size_t>(column)];
}

std::uint32_t DensityGrid::max_count() const {
  return counts_.empty() ? 0 : *std::max_element(counts_.begin(), counts_.end());
}

std::string density_class(std::uint32_t count, std::uint32_t max_count) {
  const int k = shade(count, max_count);
  return k == 0 ? std::string() : "density-" + std::to_string(k);
}

namespace {

// The counts shade k stands for: 1 .. max^(1/5), ..., max^(4/5) .. max.
std::string shade_range(int k, std::uint32_t max_count) {
  const auto bound = [&](int j) {
    return static_cast<std::uint64_t>(std::floor(std::pow(max_count, j / double(kShades))));
  };
  const std::uint64_t hi = k == kShades ? max_count : bound(k);
  const std::uint64_t lo = k == 1 ? 1 : bound(k - 1) + 1;
  return lo >= hi ? std::to_string(hi) : std::to_string(lo) + "\xE2\x80\x93" + std::to_string(hi);
}

// Right of the plot area: the shades that occur with their counts a cell, then the highlights.
void draw_side_legend(Svg& svg, double x, double y, std::uint32_t max_count,
                      const std::string& title, const std::vector<std::string>& names) {
  svg.text({x, y}, "readings a cell", Anchor::kStart, "legend-label");
  y += 6;
  for (int k = 1; k <= kShades; ++k) {
    if (max_count == 0) break;
    if (k < kShades && shade_range(k, max_count) == shade_range(k + 1, max_count)) continue;
    svg.rect({x, y, 10, 10}, "density-" + std::to_string(k));
    svg.text({x + 14, y + 9}, shade_range(k, max_count), Anchor::kStart, "legend-label");
    y += 13;
  }
  if (names.empty()) return;
  y += 10;
  svg.text({x, y}, title, Anchor::kStart, "legend-label");
  y += 4;
  for (const auto& name : names) {
    svg.circle({x + 5, y + 5}, 3, "highlight");
    svg.text({x + 14, y + 9}, name, Anchor::kStart, "legend-label");
    y += 12;
  }
}

std::vector<std::string> highlight_names(const std::vector<Highlight>& highlights) {
  std::vector<std::string> names;
  for (const auto& h : highlights) names.push_back(h.name);
  return names;
}

// One rect per run of equally shaded cells of a row: a few hundred marks, not one per cell.
template <typename CellRect>
void draw_cells(Svg& svg, const DensityGrid& grid, std::uint32_t max_count,
                const CellRect& cell_rect) {
  svg.begin_group("cells");
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.columns();) {
      const int k = shade(grid.count(c, r), max_count);
      int end = c + 1;
      while (end < grid.columns() && shade(grid.count(end, r), max_count) == k) ++end;
      if (k) svg.rect(cell_rect(c, end, r), "density-" + std::to_string(k));
      c = end;
    }
  }
  svg.end_group();
}

}  // namespace

std::string render_density(const DensityChart& chart) {
  const DensityGrid& g = chart.grid;
  const Rect area = detail::plot_area(chart.width, chart.height, chart.margins);
  const auto x =
      detail::value_axis(g.x_lo(), g.x_hi(), false, area.x, area.right(), chart.target_ticks);
  const auto y = detail::value_axis(g.y_lo(), g.y_hi(), chart.y_includes_zero, area.bottom(),
                                    area.y, chart.target_ticks);
  Svg svg(chart.width, chart.height, chart.label, "chart density");
  detail::draw_y_axis(svg, area, y.ticks, y.scale, chart.y_label);
  detail::draw_x_axis(svg, area, x.ticks, x.scale, chart.x_label);
  const double dx = (g.x_hi() - g.x_lo()) / g.columns(), dy = (g.y_hi() - g.y_lo()) / g.rows();
  draw_cells(svg, g, g.max_count(), [&](int c0, int c1, int r) {
    const double left = x.scale(g.x_lo() + c0 * dx), right = x.scale(g.x_lo() + c1 * dx);
    const double top = y.scale(g.y_lo() + (r + 1) * dy), bottom = y.scale(g.y_lo() + r * dy);
    return Rect{left, top, right - left, bottom - top};
  });
  if (chart.y_includes_zero) detail::draw_zero_line(svg, area, y.scale);
  svg.begin_group("marks");
  for (const auto& h : chart.highlights)
    svg.circle({x.scale(h.at.x), y.scale(h.at.y)}, 3.5, "highlight mark", h.tooltip);
  svg.end_group();
  if (g.total() == 0)
    svg.text({area.x + area.width / 2, area.y + area.height / 2}, "no values", Anchor::kMiddle,
             "empty-note");
  draw_side_legend(svg, area.right() + 12, area.y + 4, g.max_count(), chart.highlights_title,
                   highlight_names(chart.highlights));
  return svg.str();
}

SphereDensity::SphereDensity(int cells_across)
    : upper_(-1, 1, -1, 1, cells_across, cells_across),
      lower_(-1, 1, -1, 1, cells_across, cells_across) {}

void SphereDensity::add(const Direction& d) {
  if (const auto p = lambert_equal_area(d))
    (p->hemisphere == Hemisphere::kUpper ? upper_ : lower_).add(p->disc);
}

std::string render_sphere_density(const SphereDensity& map) {
  constexpr double kLegendWidth = 170;
  SphereMap frame;  // the discs left of the legend
  frame.width = map.width - kLegendWidth;
  frame.height = map.height;
  const SphereMapLayout layout = layout_sphere_map(frame);
  Svg svg(map.width, map.height, map.label, "chart sphere-map density");
  detail::draw_sphere_discs(svg, layout);
  // Both discs shaded on one scale, the one the legend gives.
  const std::uint32_t max_count =
      std::max(map.grid(Hemisphere::kUpper).max_count(), map.grid(Hemisphere::kLower).max_count());
  for (const Hemisphere h : {Hemisphere::kUpper, Hemisphere::kLower}) {
    const DensityGrid& g = map.grid(h);
    const double step = 2.0 / g.columns();
    draw_cells(svg, g, max_count, [&](int c0, int c1, int r) {
      const Point a = to_svg(layout, {h, {-1 + c0 * step, -1 + (r + 1) * step}});
      const Point b = to_svg(layout, {h, {-1 + c1 * step, -1 + r * step}});
      return Rect{a.x, a.y, b.x - a.x, b.y - a.y};
    });
  }
  svg.begin_group("marks");
  std::vector<std::string> names;
  for (const auto& h : map.highlights) {
    names.push_back(h.name);
    if (const auto p = lambert_equal_area(h.direction))
      svg.circle(to_svg(layout, *p), 3.5, "highlight mark", h.tooltip);
  }
  svg.end_group();
  draw_side_legend(svg, map.width - kLegendWidth + 10, 40, max_count, map.highlights_title, names);
  return svg.str();
}

}  // namespace rig::plot
