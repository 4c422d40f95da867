#include "plantkit/reconstruct/sketch_strokes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<SketchStroke> Parse(const std::string& svg,
                                double scale = 1.0,
                                double tolerance = 0.01) {
  SketchReadOptions o;
  o.scale = scale;
  o.flatten_tolerance = tolerance;
  std::vector<SketchStroke> strokes;
  const Status s = ParseSvgSketch(svg, "t.svg", o, &strokes);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return strokes;
}

Status ParseError(const std::string& svg, double scale = 1.0) {
  SketchReadOptions o;
  o.scale = scale;
  std::vector<SketchStroke> strokes;
  return ParseSvgSketch(svg, "bad.svg", o, &strokes);
}

TEST(SketchStrokesTest, PolylineAndLineFlipY) {
  const auto s = Parse(
      "<svg xmlns='http://www.w3.org/2000/svg'>"
      "<polyline class='trunk' points='0,0 0,-10 1,-20'/>"
      "<line class='main-branch' x1='0' y1='-10' x2='5' y2='-15'/></svg>",
      0.01);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s[0].has_type);
  EXPECT_EQ(s[0].branch_type, BranchType::kTrunk);
  EXPECT_EQ(s[1].branch_type, BranchType::kMainBranch);
  ASSERT_EQ(s[0].points.size(), 3u);
  EXPECT_NEAR(s[0].points[2].x(), 0.01, 1e-12);
  EXPECT_NEAR(s[0].points[2].y(), 0.20, 1e-12);  // y up, metres
  EXPECT_NEAR(s[1].points[1].y(), 0.15, 1e-12);
}

TEST(SketchStrokesTest, NestedGroupTransforms) {
  // translate(10,0) then scale(2) then rotate(90): (1,0) -> (0,1) -> (0,2) ->
  // (10,2).
  const auto s = Parse(
      "<svg><g transform='translate(10,0)'><g transform='scale(2)'>"
      "<path d='M0,0 L1,0' transform='rotate(90)'/></g></g></svg>");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].points[0].x(), 10, 1e-12);
  EXPECT_NEAR(s[0].points[1].x(), 10, 1e-12);
  EXPECT_NEAR(s[0].points[1].y(), -2, 1e-12);  // flipped
  const auto m = Parse(
      "<svg><path transform='matrix(1 0 0 1 3 4) skewX(45)' d='M0 1 L0 "
      "2'/></svg>");
  EXPECT_NEAR(m[0].points[0].x(), 4, 1e-12);
  EXPECT_NEAR(m[0].points[0].y(), -5, 1e-12);
}

TEST(SketchStrokesTest, CubicFlattenedWithinTolerance) {
  const double tol = 0.05;
  const auto s =
      Parse("<svg><path d='M0,0 C0,50 100,50 100,0'/></svg>", 1.0, tol);
  ASSERT_EQ(s.size(), 1u);
  const auto& pts = s[0].points;
  EXPECT_GT(pts.size(), 10u);
  // Dense samples of the exact curve are within the tolerance of the polyline.
  double worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = i / 2000.0, u = 1 - t;
    const Eigen::Vector2d b = 3 * u * u * t * Eigen::Vector2d(0, -50) +
                              3 * u * t * t * Eigen::Vector2d(100, -50) +
                              t * t * t * Eigen::Vector2d(100, 0);
    double best = 1e9;
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const Eigen::Vector2d a = pts[k], ab = pts[k + 1] - pts[k];
      const double tt =
          std::clamp((b - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (b - (a + tt * ab)).norm());
    }
    worst = std::max(worst, best);
  }
  EXPECT_LE(worst, tol);
  EXPECT_NEAR(pts.back().x(), 100, 1e-12);
}

TEST(SketchStrokesTest, RelativeCommandsSmoothAndQuadratic) {
  const auto s = Parse(
      "<svg><path d='m10 10 l5 0 h5 v5 c0 5 5 5 5 0 s5 -5 5 0 q5 5 10 0 t10 0 "
      "z'/></svg>",
      1.0, 0.1);
  ASSERT_EQ(s.size(), 1u);
  // Closed path: ends where it started (10, 10) -> flipped y.
  EXPECT_NEAR(s[0].points.back().x(), 10, 1e-9);
  EXPECT_NEAR(s[0].points.back().y(), -10, 1e-9);
  // Through the end of each command: (15,10), (20,10), (20,15), (25,15),
  // (30,15), (40,15), (50,15).
  auto has = [&](double x, double y) {
    for (const auto& p : s[0].points)
      if (std::abs(p.x() - x) < 1e-9 && std::abs(p.y() + y) < 1e-9) return true;
    return false;
  };
  for (auto xy : {std::pair<double, double>{15, 10},
                  {20, 10},
                  {20, 15},
                  {25, 15},
                  {30, 15},
                  {40, 15},
                  {50, 15}}) {
    EXPECT_TRUE(has(xy.first, xy.second)) << xy.first << "," << xy.second;
  }
}

TEST(SketchStrokesTest, ArcIsOnTheCircle) {
  // Half circle of radius 10 from (0,0) to (20,0), compact flags "0 01".
  const auto s =
      Parse("<svg><path d='M0,0 A10,10 0 0120,0'/></svg>", 1.0, 0.01);
  ASSERT_EQ(s.size(), 1u);
  for (const auto& p : s[0].points) {
    EXPECT_NEAR((p - Eigen::Vector2d(10, 0)).norm(), 10.0, 1e-9);
  }
  EXPECT_GT(s[0].points.size(), 20u);
}

TEST(SketchStrokesTest, SubpathsAreStrokesAndHiddenSkipped) {
  const auto s = Parse(
      "<svg><defs><path id='d' d='M0 0 L1 1'/></defs>"
      "<path id='p' d='M0 0 L0 -10 M0 -5 L4 -8'/>"
      "<path style='display:none' d='M0 0 L9 9'/><rect width='3' "
      "height='3'/></svg>");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].id, "p");
  EXPECT_EQ(s[1].id, "p#1");
}

TEST(SketchStrokesTest, ColourTypeAndWidth) {
  SketchReadOptions o;
  o.scale = 0.001;
  o.colour_types["#8b4513"] = BranchType::kTrunk;
  o.colour_types["#00aa00"] = BranchType::kShoot;
  std::vector<SketchStroke> s;
  ASSERT_TRUE(ParseSvgSketch("<svg><g style='stroke:#0a0'><path d='M0 0 L0 -9' "
                             "style='stroke:SaddleBrown;stroke-width:8' "
                             "transform='scale(2)'/><path d='M0 0 L1 1' "
                             "stroke-width='1'/></g></svg>",
                             "c.svg", o, &s)
                  .ok());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].branch_type, BranchType::kTrunk);
  EXPECT_NEAR(s[0].width, 0.016, 1e-12);  // 8 user units x scale 2 x 1 mm
  EXPECT_EQ(s[1].branch_type, BranchType::kShoot);
  std::string c;
  EXPECT_TRUE(NormalizeSketchColour("rgb(139, 69, 19)", &c));
  EXPECT_EQ(c, "#8b4513");
  EXPECT_FALSE(NormalizeSketchColour("none", &c));
}

TEST(SketchStrokesTest, ScaleFromDataScaleOrRefused) {
  SketchReadOptions o;
  std::vector<SketchStroke> s;
  SketchReadSummary sum;
  ASSERT_TRUE(
      ParseSvgSketch("<svg data-scale='0.002'><path d='M0 0 L0 -500'/></svg>",
                     "d.svg", o, &s, &sum)
          .ok());
  EXPECT_NEAR(s[0].points[1].y(), 1.0, 1e-12);
  EXPECT_EQ(sum.scale_source, "data-scale");
  const Status none =
      ParseSvgSketch("<svg><path d='M0 0 L0 -500'/></svg>", "n.svg", o, &s);
  EXPECT_EQ(none.code(), StatusCode::kInvalidInput);
  EXPECT_NE(none.message().find("--scale"), std::string::npos);
}

TEST(SketchStrokesTest, MalformedInputsNameTheProblem) {
  EXPECT_NE(ParseError("<svg><path d='M0 0 L").message().find("bad.svg"),
            std::string::npos);
  EXPECT_NE(ParseError("<svg><path id='x' d='M0 0 K 3 3'/></svg>")
                .message()
                .find("unknown command"),
            std::string::npos);
  EXPECT_NE(ParseError("<svg><path d='M0 0 L1 1' transform='warp(3)'/></svg>")
                .message()
                .find("unsupported transform"),
            std::string::npos);
  EXPECT_NE(ParseError("<html/>").message().find("not <svg>"),
            std::string::npos);
  EXPECT_NE(ParseError("<svg><rect/></svg>").message().find("no strokes"),
            std::string::npos);
  EXPECT_NE(ParseError("<svg>\n<polyline points='1 2 3'/></svg>")
                .message()
                .find("bad.svg:2"),
            std::string::npos);
  std::string deep = "<svg>";
  for (int i = 0; i < 100000; ++i) deep += "<g>";
  EXPECT_NE(ParseError(deep).message().find("nested deeper"),
            std::string::npos);
}

TEST(SketchStrokesTest, JsonPolylines) {
  SketchReadOptions o;
  std::vector<SketchStroke> s;
  ASSERT_TRUE(ParseJsonSketch(R"({"scale": 0.01, "strokes": [
      {"id": "t", "type": "trunk", "points": [[0, 0], [0, 100]], "width": 4},
      {"type": "main-branch", "points": [[0, 50], [30, 80]]}]})",
                              "s.json", o, &s)
                  .ok());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].points[1].y(), 1.0, 1e-12);
  EXPECT_NEAR(s[0].width, 0.04, 1e-12);
  EXPECT_EQ(s[1].branch_type, BranchType::kMainBranch);
  const Status bad =
      ParseJsonSketch(R"({"scale": 1, "strokes": [{"points": [[0, 0], [1]]}]})",
                      "s.json", o, &s);
  EXPECT_NE(bad.message().find("strokes[0].points[1]"), std::string::npos);
  const Status type = ParseJsonSketch(
      R"({"scale": 1, "strokes": [{"type": "twig", "points": [[0, 0], [1, 1]]}]})",
      "s.json", o, &s);
  EXPECT_NE(type.message().find("strokes[0].type"), std::string::npos);
  // A number overflowing a double is bad input, not an exception.
  const Status overflow = ParseJsonSketch(R"({"scale": 1e999, "strokes": []})",
                                          "o.json", SketchReadOptions(), &s);
  EXPECT_EQ(overflow.code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace plantkit
