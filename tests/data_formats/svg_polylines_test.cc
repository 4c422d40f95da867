#include "plantkit/data_formats/svg_polylines.h"

#include <gtest/gtest.h>

#include <string>

namespace plantkit {
namespace {

const char* kDrawing =
    R"svg(<svg xmlns="http://www.w3.org/2000/svg" data-scale="0.01">
  <g class="layer trunk" style="stroke:#A52A2A;stroke-width:2" transform="translate(10,20)">
    <g transform="scale(2)">
      <path id="p" class="a b" d="M0 0 L0 -10 M5 0 L5 -5"/>
    </g>
    <rect id="r" width="3" height="3"/>
    <path id="dot" d="M1 1"/>
  </g>
  <g style="display:none"><line id="hidden" x1="0" y1="0" x2="1" y2="1"/></g>
  <line id="l" x1="0" y1="0" x2="3" y2="4" stroke="none"/>
</svg>
)svg";

TEST(SvgPolylines, AttributesGeometryAndSkippedElements) {
  SvgDrawing d;
  const Status s = ParseSvgPolylines(kDrawing, "d.svg", SvgReadOptions(), &d);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(d.polylines.size(), 3u);
  const SvgPolyline& a = d.polylines[0];
  EXPECT_EQ(a.element, "path");
  EXPECT_EQ(a.id, "p");
  EXPECT_EQ(a.subpath, 0);
  EXPECT_EQ(a.index, 0);
  EXPECT_EQ(a.line, 4);
  EXPECT_EQ(a.classes, (std::vector<std::string>{"a", "b"}));
  // Innermost first; only enclosing elements with a class attribute.
  EXPECT_EQ(a.ancestor_classes, (std::vector<std::string>{"layer trunk"}));
  EXPECT_EQ(a.stroke_colour, "#a52a2a");
  EXPECT_DOUBLE_EQ(a.width, 4.0);  // 2 user units scaled by 2
  // User units after the transforms, y up.
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_TRUE(a.points[0].isApprox(Eigen::Vector2d(10, -20)));
  EXPECT_TRUE(a.points[1].isApprox(Eigen::Vector2d(10, 0)));
  EXPECT_EQ(d.polylines[1].id, "p");
  EXPECT_EQ(d.polylines[1].subpath, 1);
  EXPECT_EQ(d.polylines[2].id, "l");
  EXPECT_EQ(d.polylines[2].stroke_colour, "");  // "none" is not a colour
  EXPECT_EQ(d.skipped_shapes, 1);
  ASSERT_EQ(d.skipped.size(), 2u);
  EXPECT_EQ(d.skipped[0].id, "r");
  EXPECT_EQ(d.skipped[0].reason, "not a line (rect)");
  EXPECT_EQ(d.skipped[1].id, "dot");
  EXPECT_EQ(d.skipped[1].reason, "fewer than two distinct points");
  EXPECT_EQ(d.scale_source, "");
  EXPECT_DOUBLE_EQ(d.scale, 1.0);
}

TEST(SvgPolylines, MetresFromDataScaleOrOption) {
  SvgReadOptions o;
  o.units = SvgReadOptions::Units::kMetres;
  SvgDrawing d;
  ASSERT_TRUE(ParseSvgPolylines(kDrawing, "d.svg", o, &d).ok());
  EXPECT_EQ(d.scale_source, "data-scale");
  EXPECT_TRUE(d.polylines[0].points[0].isApprox(Eigen::Vector2d(0.1, -0.2)));
  EXPECT_DOUBLE_EQ(d.polylines[0].width, 0.04);
  o.scale = 1.0;
  ASSERT_TRUE(ParseSvgPolylines(kDrawing, "d.svg", o, &d).ok());
  EXPECT_EQ(d.scale_source, "option");
  EXPECT_TRUE(d.polylines[0].points[0].isApprox(Eigen::Vector2d(10, -20)));
  o.scale = 0.0;
  o.missing_scale_hint = "say how big it is";
  const Status s = ParseSvgPolylines(
      "<svg><line x1='0' y1='0' x2='1' y2='1'/></svg>", "n.svg", o, &d);
  EXPECT_EQ(s.message(), "n.svg: no scale: say how big it is");
}

TEST(SvgPolylines, EmptyDrawingsAndErrors) {
  SvgReadOptions o;
  SvgDrawing d;
  const std::string empty = "<svg><rect id='r'/></svg>";
  Status s = ParseSvgPolylines(empty, "e.svg", o, &d);
  EXPECT_NE(s.message().find("e.svg: no strokes"), std::string::npos);
  o.allow_empty = true;
  s = ParseSvgPolylines(empty, "e.svg", o, &d);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(d.polylines.empty());
  EXPECT_EQ(d.skipped.size(), 1u);
  s = ParseSvgPolylines("<svg>\n<path id='q' d='M0 0 C 1 1'/></svg>", "b.svg",
                        o, &d);
  EXPECT_EQ(s.message(),
            "b.svg:2: <path> id 'q': path data at character 10: curveto "
            "needs 6 numbers");
  s = ReadSvgPolylines("/nonexistent/x.svg", o, &d);
  EXPECT_FALSE(s.ok());
}

}  // namespace
}  // namespace plantkit
