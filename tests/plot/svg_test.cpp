#include "rig/plot/svg.h"

#include <gtest/gtest.h>

namespace rig::plot {
namespace {

TEST(Svg, EscapesEveryCharacterThatCouldEndTextOrAnAttribute) {
  EXPECT_EQ(escape_xml(R"(<script>alert("x" & 'y')</script>)"),
            "&lt;script&gt;alert(&quot;x&quot; &amp; &#39;y&#39;)&lt;/script&gt;");
  EXPECT_EQ(escape_xml("tab\tnew\nline"), "tab\tnew\nline");
  EXPECT_EQ(escape_xml(std::string("a\x01"
                                   "b")),
            "a\xEF\xBF\xBD"
            "b");
  EXPECT_EQ(escape_xml("B\xC3\xBC"
                       "ro"),
            "B\xC3\xBC"
            "ro");  // UTF-8 as it is
}

TEST(Svg, WritesNumbersWithAtMostTwoDecimalsAndNoNegativeZero) {
  EXPECT_EQ(svg_number(12), "12");
  EXPECT_EQ(svg_number(12.5), "12.5");
  EXPECT_EQ(svg_number(1.0 / 3), "0.33");
  EXPECT_EQ(svg_number(-0.001), "0");
  EXPECT_EQ(svg_number(-2.675), "-2.67");  // -2.67499999... in binary
}

TEST(Svg, HasAViewBoxAndEscapesItsLabelTextAndTooltips) {
  Svg svg(300, 200, "a <b> figure");
  svg.rect({1, 2, 3, 4}, "bar", "\"><img src=x onerror=alert(1)>");
  svg.text({5, 6}, "</svg><script>", Anchor::kMiddle, "label");
  svg.begin_group("g");  // left open: closed by str()
  const std::string out = svg.str();
  EXPECT_EQ(
      out.rfind("<svg viewBox=\"0 0 300 200\" role=\"img\" aria-label=\"a &lt;b&gt; figure\">", 0),
      0u)
      << out;
  EXPECT_NE(out.find("<rect class=\"bar\" x=\"1\" y=\"2\" width=\"3\" height=\"4\"><title>"
                     "&quot;&gt;&lt;img src=x onerror=alert(1)&gt;</title></rect>"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(">&lt;/svg&gt;&lt;script&gt;</text>"), std::string::npos) << out;
  EXPECT_EQ(out.find("<img"), std::string::npos);
  EXPECT_EQ(out.find("<script"), std::string::npos);
  EXPECT_EQ(out.substr(out.size() - 10), "</g></svg>");
}

TEST(Svg, BuildsPathDataFromNumbers) {
  PathData d;
  d.move_to({0, 1}).line_to({2.5, -3}).close();
  EXPECT_EQ(d.str(), "M0 1 L2.5 -3 Z");
}

}  // namespace
}  // namespace rig::plot
