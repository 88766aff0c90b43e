#include "rig/plot/svg.h"

#include <cmath>
#include <cstdio>

namespace rig::plot {

std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += "\xEF\xBF\xBD";  // U+FFFD: XML 1.0 has no way to write these
        else
          out += ch;
    }
  }
  return out;
}

std::string svg_number(double value) {
  if (!std::isfinite(value)) return "0";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  std::string out = text;
  while (out.back() == '0') out.pop_back();
  if (out.back() == '.') out.pop_back();
  if (out == "-0") out = "0";
  return out;
}

namespace {

std::string_view anchor_name(Anchor anchor) {
  switch (anchor) {
    case Anchor::kStart:
      return "start";
    case Anchor::kMiddle:
      return "middle";
    case Anchor::kEnd:
      return "end";
  }
  return "start";
}

}  // namespace

Svg::Svg(double width, double height, std::string_view label, std::string_view css_class) {
  head_ = "<svg viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
          "\" role=\"img\" aria-label=\"" + escape_xml(label) + "\"";
  if (!css_class.empty()) head_ += " class=\"" + escape_xml(css_class) + "\"";
  head_ += ">";
  body_ = "<title>" + escape_xml(label) + "</title>";
}

void Svg::open_mark(std::string_view element, std::string_view css_class) {
  body_ += "<";
  body_ += element;
  if (!css_class.empty()) body_ += " class=\"" + escape_xml(css_class) + "\"";
}

void Svg::close_mark(std::string_view element, std::string_view tooltip) {
  if (tooltip.empty()) {
    body_ += "/>";
    return;
  }
  body_ += "><title>" + escape_xml(tooltip) + "</title></";
  body_ += element;
  body_ += ">";
}

void Svg::rect(const Rect& r, std::string_view css_class, std::string_view tooltip) {
  open_mark("rect", css_class);
  body_ += " x=\"" + svg_number(r.x) + "\" y=\"" + svg_number(r.y) + "\" width=\"" +
           svg_number(r.width) + "\" height=\"" + svg_number(r.height) + "\"";
  close_mark("rect", tooltip);
}

void Svg::circle(Point centre, double radius, std::string_view css_class,
                 std::string_view tooltip) {
  open_mark("circle", css_class);
  body_ += " cx=\"" + svg_number(centre.x) + "\" cy=\"" + svg_number(centre.y) + "\" r=\"" +
           svg_number(radius) + "\"";
  close_mark("circle", tooltip);
}

void Svg::line(Point from, Point to, std::string_view css_class) {
  open_mark("line", css_class);
  body_ += " x1=\"" + svg_number(from.x) + "\" y1=\"" + svg_number(from.y) + "\" x2=\"" +
           svg_number(to.x) + "\" y2=\"" + svg_number(to.y) + "\"";
  close_mark("line", {});
}

void Svg::path(std::string_view d, std::string_view css_class, std::string_view tooltip) {
  open_mark("path", css_class);
  body_ += " d=\"" + escape_xml(d) + "\"";
  close_mark("path", tooltip);
}

void Svg::text(Point at, std::string_view text, Anchor anchor, std::string_view css_class,
               double rotate_deg) {
  open_mark("text", css_class);
  body_ += " x=\"" + svg_number(at.x) + "\" y=\"" + svg_number(at.y) + "\" text-anchor=\"";
  body_ += anchor_name(anchor);
  body_ += "\"";
  if (rotate_deg != 0)
    body_ += " transform=\"rotate(" + svg_number(rotate_deg) + " " + svg_number(at.x) + " " +
             svg_number(at.y) + ")\"";
  body_ += ">" + escape_xml(text) + "</text>";
}

void Svg::begin_group(std::string_view css_class) {
  open_mark("g", css_class);
  body_ += ">";
  ++open_groups_;
}

void Svg::end_group() {
  if (open_groups_ == 0) return;
  body_ += "</g>";
  --open_groups_;
}

std::string Svg::str() const {
  std::string out = head_ + body_;
  for (int i = 0; i < open_groups_; ++i) out += "</g>";
  return out + "</svg>";
}

PathData& PathData::move_to(Point p) {
  d_ += (d_.empty() ? "M" : " M") + svg_number(p.x) + " " + svg_number(p.y);
  return *this;
}

PathData& PathData::line_to(Point p) {
  d_ += " L" + svg_number(p.x) + " " + svg_number(p.y);
  return *this;
}

PathData& PathData::close() {
  d_ += " Z";
  return *this;
}

std::string_view plot_css() {
  return R"css(
svg { display: block; width: 100%; height: auto; font-family: system-ui, "DejaVu Sans", Arial, sans-serif; font-size: 11px; }
svg .axis { stroke: #333; stroke-width: 1; fill: none; }
svg .grid { stroke: #ddd; stroke-width: 0.6; fill: none; }
svg .zero { stroke: #555; stroke-width: 1; stroke-dasharray: 3 2; fill: none; }
svg .tick-label { fill: #333; }
svg .axis-label { fill: #111; font-weight: 600; }
svg .category-label { fill: #333; }
svg .legend-label { fill: #111; }
svg .empty-note { fill: #777; font-style: italic; }
svg .series-0 { fill: #9e9e9e; stroke: #616161; }
svg .series-1 { fill: #1f77b4; stroke: #12476d; }
svg .series-2 { fill: #ff7f0e; stroke: #a35208; }
svg .series-3 { fill: #2ca02c; stroke: #1b631b; }
svg .series-4 { fill: #d62728; stroke: #861819; }
svg .series-5 { fill: #9467bd; stroke: #5c3f78; }
svg rect[class^="series-"], svg rect.bar { stroke-width: 0.5; }
svg .disc { fill: #fafafa; stroke: #333; stroke-width: 1; }
svg .graticule { fill: none; stroke: #ccc; stroke-width: 0.6; }
svg .mark { stroke-width: 0.8; }
svg .density-1 { fill: #deebf7; } svg .density-2 { fill: #9ecae1; } svg .density-3 { fill: #6baed6; }
svg .density-4 { fill: #3182bd; } svg .density-5 { fill: #08519c; }
svg .highlight { fill: #d62728; stroke: #5a0f10; }
svg path.line { fill: none; stroke-width: 1.2; }
svg .band-step { fill: #eef3f8; stroke: none; }
)css";
}

}  // namespace rig::plot
