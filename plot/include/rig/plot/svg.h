// SVG text, escaped by construction (STYLE.md, 13): every string that reaches the output goes
// through escape_xml(), so a label or a title can never open an element or end an attribute.
// Coordinates are user units of the viewBox; the document scales to its container's width.
#pragma once

#include <string>
#include <string_view>

namespace rig::plot {

struct Point {
  double x = 0;
  double y = 0;
};

// x, y: the top-left corner (SVG's y grows downwards); width, height >= 0.
struct Rect {
  double x = 0;
  double y = 0;
  double width = 0;
  double height = 0;
  double right() const { return x + width; }
  double bottom() const { return y + height; }
};

// Text and attribute values for XML and HTML: & < > " ' become entities; bytes that XML 1.0
// forbids (C0 controls other than tab, newline, carriage return) become U+FFFD.
std::string escape_xml(std::string_view text);

// A coordinate as SVG text: at most 2 decimals, no trailing zeros, never "-0".
std::string svg_number(double value);

enum class Anchor { kStart, kMiddle, kEnd };

// One <svg> element, written mark by mark. `css_class` names come from code (the caller's
// stylesheet styles them) and are escaped like any other attribute; `tooltip` becomes the
// mark's <title>, which browsers show on hover.
class Svg {
 public:
  // viewBox="0 0 width height"; `label` is the figure's accessible name (role="img").
  Svg(double width, double height, std::string_view label, std::string_view css_class = {});

  void rect(const Rect& r, std::string_view css_class, std::string_view tooltip = {});
  void circle(Point centre, double radius, std::string_view css_class,
              std::string_view tooltip = {});
  void line(Point from, Point to, std::string_view css_class);
  // `d` is path data built from numbers (PathData), never from user text.
  void path(std::string_view d, std::string_view css_class, std::string_view tooltip = {});
  // `rotate_deg` turns the text about its anchor point (e.g. -45 for long axis labels).
  void text(Point at, std::string_view text, Anchor anchor, std::string_view css_class,
            double rotate_deg = 0);
  void begin_group(std::string_view css_class);
  void end_group();

  // The finished element, "<svg ...>...</svg>". Groups left open are closed.
  std::string str() const;

 private:
  void open_mark(std::string_view element, std::string_view css_class);
  void close_mark(std::string_view element, std::string_view tooltip);

  std::string head_;
  std::string body_;
  int open_groups_ = 0;
};

// Path data: "M x y L x y ... Z" with svg_number() coordinates.
class PathData {
 public:
  PathData& move_to(Point p);
  PathData& line_to(Point p);
  PathData& close();
  const std::string& str() const { return d_; }

 private:
  std::string d_;
};

// The stylesheet the marks' classes expect: axes, grid, labels, the default series palette
// (series-0 .. series-5) and the sphere map's graticule. For a <style> element of the page.
std::string_view plot_css();

}  // namespace rig::plot
