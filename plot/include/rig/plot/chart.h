// What every cartesian chart of rig::plot shares: its size, its margins and its legend.
#pragma once

#include <cstddef>
#include <string>

namespace rig::plot {

// Room around the plot area, in the viewBox's units: the y axis' tick labels and title on the
// left, the legend on top, the category labels and the x axis' title below.
struct ChartMargins {
  double left = 64;
  double right = 12;
  double top = 30;
  double bottom = 46;
};

// The shape of a scatter series' points, and of its swatch in the legend.
enum class Marker { kCircle, kSquare, kTriangle };

// A series' class when the caller gives none: "series-<index % 6>" (plot_css() colours them).
std::string default_series_class(std::size_t index);

}  // namespace rig::plot
