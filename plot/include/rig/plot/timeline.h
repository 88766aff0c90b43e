// A timeline: spans (e.g. a run's steps) in labelled rows over a time axis in seconds, and
// point marks (e.g. events) in a row of their own below.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rig/plot/axis.h"
#include "rig/plot/chart.h"
#include "rig/plot/svg.h"

namespace rig::plot {

struct TimelineSpan {
  std::size_t row = 0;  // index into TimelineChart::rows
  double start_s = 0;
  double end_s = 0;
  std::string css_class;
  std::string tooltip;
};

struct TimelineMark {
  double t_s = 0;
  std::string css_class;
  std::string tooltip;
};

struct TimelineChart {
  std::string label;
  std::vector<std::string> rows;  // top to bottom
  std::vector<TimelineSpan> spans;
  std::string marks_row;  // the marks' row title; no row when there are no marks
  std::vector<TimelineMark> marks;
  std::string x_label = "time since start, s";
  double width = 720;
  double row_height = 22;
  ChartMargins margins{96, 12, 30, 46};
  int target_ticks = 8;
};

// Spans narrower than this (in the viewBox's units) are widened about their centre to stay
// visible.
inline constexpr double kMinSpanWidth = 1.5;

struct TimelineLayout {
  double height = 0;  // margins plus one row_height per row (and the marks' row)
  Rect area;
  Ticks ticks;
  LinearScale x;             // seconds -> SVG x
  std::vector<Rect> spans;   // in the order of TimelineChart::spans (non-finite ones: empty)
  std::vector<Point> marks;  // centres, in the order of TimelineChart::marks
};

// Geometry only: the time axis spans every start, end and mark, and 0.
TimelineLayout layout_timeline(const TimelineChart& chart);

// The <svg>: one <rect> per span, one <circle> per mark.
std::string render_timeline(const TimelineChart& chart);

}  // namespace rig::plot
