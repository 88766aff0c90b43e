// Density plots (issue 25): many points as counts in a grid of cells, each cell drawn as a
// rectangle shaded by its count, so that a figure of 10^6 readings has at most columns x rows
// marks; the few points a person must find (the worst readings) are drawn one by one over the
// cells and named in the legend. Binning is one pass with bounded state: the caller gives the
// grid's range first (from its own pass over the data) and adds the points one at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/sphere_map.h"
#include "rig/plot/svg.h"

namespace rig::plot {

// Counts of points in columns x rows equal cells over [x_lo, x_hi] x [y_lo, y_hi] (a range of
// zero width is widened to one unit around it). Points outside or not finite are not counted.
class DensityGrid {
 public:
  DensityGrid() = default;
  DensityGrid(double x_lo, double x_hi, double y_lo, double y_hi, int columns, int rows);
  void add(Point p);
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  double x_lo() const { return x_lo_; }
  double x_hi() const { return x_hi_; }
  double y_lo() const { return y_lo_; }
  double y_hi() const { return y_hi_; }
  std::uint32_t count(int column, int row) const;  // row 0 at y_lo
  std::uint32_t max_count() const;
  std::uint64_t total() const { return total_; }
  // Every cell's count, row by row from row 0; and the counts a grid of this size was given
  // before (a summary stored with them): false, changing nothing, when they do not fit it.
  const std::vector<std::uint32_t>& counts() const { return counts_; }
  bool restore_counts(std::vector<std::uint32_t> counts);

 private:
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  int columns_ = 0, rows_ = 0;
  std::vector<std::uint32_t> counts_;
  std::uint64_t total_ = 0;
};

// A point drawn over the cells, named in the legend (e.g. "t123: 812.4 nT").
struct Highlight {
  std::string name;
  Point at;  // data coordinates (a direction's map point for a sphere density)
  std::string tooltip;
};

// The shade of a cell: "density-1" (one point) to "density-5" (the grid's largest count), on
// a logarithmic scale; empty for a cell without points.
std::string density_class(std::uint32_t count, std::uint32_t max_count);

struct DensityChart {
  std::string label;
  std::string x_label;
  std::string y_label;
  DensityGrid grid;
  std::string highlights_title;  // the legend's heading over the highlights' names
  std::vector<Highlight> highlights;
  bool y_includes_zero = true;  // and a dashed line at 0
  double width = 720;
  double height = 280;
  ChartMargins margins{64, 170, 30, 46};  // the legend on the right
  int target_ticks = 5;
};

// The <svg>: axes, one <rect> per run of cells of a shade in a row, one <circle> per
// highlight, the legend (shades with the counts they stand for, then the highlights' names).
std::string render_density(const DensityChart& chart);

// Directions on the sphere map (sphere_map.h) as counts: a grid of cells over each
// hemisphere's disc; the highlights' `at` is ignored, `direction` places them.
struct SphereHighlight {
  std::string name;
  Direction direction;
  std::string tooltip;
};

class SphereDensity {
 public:
  explicit SphereDensity(int cells_across = 36);
  void add(const Direction& d);
  std::string label;
  std::vector<SphereHighlight> highlights;
  std::string highlights_title;
  double width = 720;
  double height = 380;
  const DensityGrid& grid(Hemisphere h) const { return h == Hemisphere::kUpper ? upper_ : lower_; }
  DensityGrid& grid(Hemisphere h) { return h == Hemisphere::kUpper ? upper_ : lower_; }

 private:
  DensityGrid upper_, lower_;
};

std::string render_sphere_density(const SphereDensity& map);

}  // namespace rig::plot
