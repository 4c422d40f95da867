// Flower organ strokes given as "FILE.svg#ID" (flower_description.h): the
// same strokes as JSON arrays and as SVG elements give the same flower, a
// Bézier is flattened within the tolerance, and bad references give one
// message naming the field and the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_util.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace plantkit {
namespace flower {
namespace {

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A flower whose every stroke field is set; `strokes` holds the values of the
// fields (JSON arrays or SVG references), in the order of the placeholders.
std::string Description(const std::vector<std::string>& s) {
  return "{\"name\": \"svg test\", \"formula\": \"* K5 C5 A5 G(3)\", "
         "\"petal\": {\"left\": " +
         s[0] + ", \"right\": " + s[1] + ", \"vein\": " + s[2] +
         ", \"strokes\": [{\"direction\": \"across\", \"at\": 0.5, "
         "\"points\": " +
         s[3] + "}, {\"direction\": \"along\", \"points\": " + s[4] +
         "}]}, \"stamen\": {\"filament\": " + s[5] + ", \"anther\": " + s[6] +
         "}, \"pistil\": {\"outline\": " + s[7] + "}}";
}

// Strokes in the SVG below, user units 1/8192 m (a power of two, so that
// both routes give the same bits: the inflated pistil's Delaunay
// triangulation of an outline with cocircular points, which splitting its
// long edges makes, flips with the last bit of a coordinate), drawn base down
// (y down in SVG), under group transforms; as JSON in metres, y up, placed by
// each field's convention. The petal's tip is not a point: triangles of
// coincident vertices are dropped, and whether two tips coincide exactly
// would depend on the last bit of a coordinate.
const char* kSvg = R"svg(<?xml version="1.0"?>
<svg xmlns="http://www.w3.org/2000/svg" data-scale="0.0001220703125" viewBox="0 0 1000 600">
  <g transform="translate(100,500)">
    <polyline id="left" points="-20,0 -60,-150 -50,-250 -5,-300"/>
    <g transform="matrix(-1,0,0,1,0,0)">
      <polyline id="right" points="-20,0 -60,-150 -50,-250 -5,-300"/>
    </g>
    <path id="vein" d="M 0,0 L 5,-150 L 0,-300"/>
  </g>
  <g transform="translate(300,400) scale(2)">
    <path id="across" d="m 0,5 l 50,-5 l 50,5"/>
    <path id="along" d="M 0,0 L 60,-10 L 100,-40"/>
  </g>
  <g transform="translate(600,500)">
    <path id="filament" d="m 0,0 l 10,-60 l -5,-60"/>
    <line id="anther" x1="30" y1="0" x2="25" y2="-40"/>
    <path id="outline" d="M 0,0 L 20,-30 L 6,-60 L 4,-200 L 13,-220 L -11,-223 L -5,-198 L -7,-61 L -18,-33 Z"/>
    <rect id="box" x="0" y="0" width="10" height="10"/>
    <path id="two" d="M 0,0 L 10,10 M 20,20 L 30,30"/>
    <path id="dot" d="M 5,5 Z"/>
  </g>
</svg>
)svg";

// The same strokes as JSON arrays [m], written from the user-unit values
// below: left/right/vein as drawn (translated by the group, y flipped), the
// cross-sections normalized (x span -> u or v, displacement from the first
// point), filament and anther from (0, 0), the outline's bottom centre at
// (0, 0).
constexpr double kUnit = 1.0 / 8192;  // m per user unit

std::string Json(const std::vector<std::pair<double, double>>& p,
                 double x_unit = kUnit) {
  std::ostringstream o;
  o.precision(17);
  o << "[";
  for (size_t i = 0; i < p.size(); ++i)
    o << (i ? ", [" : "[") << p[i].first * x_unit << ", " << p[i].second * kUnit
      << "]";
  o << "]";
  return o.str();
}

const std::vector<std::string> kJson = {
    Json({{80, -500}, {40, -350}, {50, -250}, {95, -200}}),
    Json({{120, -500}, {160, -350}, {150, -250}, {105, -200}}),
    Json({{100, -500}, {105, -350}, {100, -200}}),
    Json({{-1, 0}, {0, 10}, {1, 0}}, 1.0),
    Json({{0, 0}, {0.6, 20}, {1, 80}}, 1.0),
    Json({{0, 0}, {10, 60}, {5, 120}}),
    Json({{0, 0}, {-5, 40}}),
    Json({{-1, 0},
          {19, 30},
          {5, 60},
          {3, 200},
          {12, 220},
          {-12, 223},
          {-6, 198},
          {-8, 61},
          {-19, 33}})};

std::vector<std::string> References(const std::string& file) {
  std::vector<std::string> r;
  for (const char* id : {"left", "right", "vein", "across", "along", "filament",
                         "anther", "outline"})
    r.push_back("\"" + file + "#" + id + "\"");
  return r;
}

TriangleMesh Mesh(const FlowerDescription& d) {
  TriangleMesh mesh;
  const Status s = BuildFlowerMesh(d, FlowerOptions(), &mesh);
  EXPECT_TRUE(s.ok()) << s.message();
  return mesh;
}

double MaxVertexDistance(const TriangleMesh& a, const TriangleMesh& b) {
  EXPECT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(a.indices.size(), b.indices.size());
  for (size_t i = 0; i < std::min(a.indices.size(), b.indices.size()); ++i) {
    if (a.indices[i] != b.indices[i]) {
      ADD_FAILURE() << "index " << i << " of " << a.indices.size() << ": "
                    << a.indices[i] << " vs " << b.indices[i];
      break;
    }
  }
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.positions.size(), b.positions.size()); ++i)
    worst = std::max(
        worst, static_cast<double>((a.positions[i] - b.positions[i]).norm()));
  return worst;
}

TEST(FlowerSvgStrokes, SvgStrokesGiveTheSameFlowerAsJsonArrays) {
  const std::string dir = testing::TempDir("flower_svg_same");
  Write(dir + "/organs.svg", kSvg);
  Write(dir + "/from_json.json", Description(kJson));
  Write(dir + "/from_svg.json", Description(References("organs.svg")));
  FlowerDescription from_json, from_svg;
  Status s = ReadFlowerDescription(dir + "/from_json.json", &from_json);
  ASSERT_TRUE(s.ok()) << s.message();
  s = ReadFlowerDescription(dir + "/from_svg.json", &from_svg);
  ASSERT_TRUE(s.ok()) << s.message();
  // The fields themselves (polylines: exact up to rounding).
  auto same = [](const std::vector<Eigen::Vector2d>& a,
                 const std::vector<Eigen::Vector2d>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i)
      EXPECT_LT((a[i] - b[i]).norm(), 1e-12) << what << " point " << i;
  };
  same(from_svg.petal.left, from_json.petal.left, "left");
  same(from_svg.petal.right, from_json.petal.right, "right");
  same(from_svg.petal.vein, from_json.petal.vein, "vein");
  ASSERT_EQ(from_svg.petal.strokes.size(), 2u);
  same(from_svg.petal.strokes[0].points, from_json.petal.strokes[0].points,
       "across");
  same(from_svg.petal.strokes[1].points, from_json.petal.strokes[1].points,
       "along");
  same(from_svg.stamen.filament, from_json.stamen.filament, "filament");
  same(from_svg.stamen.anther, from_json.stamen.anther, "anther");
  same(from_svg.pistil.outline, from_json.pistil.outline, "outline");
  // And the organ geometry: every vertex of the flower.
  const TriangleMesh a = Mesh(from_json), b = Mesh(from_svg);
  EXPECT_EQ(MaxVertexDistance(a, Mesh(from_json)), 0.0) << "deterministic";
  ASSERT_GT(a.positions.size(), 100u);
  EXPECT_LT(MaxVertexDistance(a, b), 1e-6);  // float storage
  // In memory, the source's directory is where the SVG is looked for, not the
  // working directory.
  EXPECT_TRUE(ParseFlowerDescription(Description(References("organs.svg")),
                                     dir + "/in_memory.json", &from_svg)
                  .ok());
}

// A petal edge drawn as one cubic Bézier: the points lie on the curve and the
// curve stays within the flattening tolerance (0.1 user units) of the
// polyline; the petal equals one built from the densely sampled curve.
TEST(FlowerSvgStrokes, BezierStrokeFlattenedWithinTolerance) {
  const std::string dir = testing::TempDir("flower_svg_bezier");
  const double unit = 0.0001;  // m per user unit
  Write(
      dir + "/f.svg",
      "<svg xmlns='http://www.w3.org/2000/svg' data-scale='0.0001'>"
      "<g transform='translate(50,200)'><g transform='translate(-50,-200)'>"
      "<path id='left' d='M -20,0 C -80,-60 -70,-200 -5,-300'/></g></g></svg>");
  const std::string head =
      R"({"formula": "* K5 C5 A5 G1", "petal": {"right": [[0.002, 0], [0.008, 0.006], [0.007, 0.02], [0.0005, 0.03]], "left": )";
  FlowerDescription svg, dense;
  Status s =
      ParseFlowerDescription(head + "\"f.svg#left\"}}", dir + "/d.json", &svg);
  ASSERT_TRUE(s.ok()) << s.message();
  // The exact curve in metres, y up.
  const Eigen::Vector2d p0(-20, 0), p1(-80, 60), p2(-70, 200), p3(-5, 300);
  auto curve = [&](double t) {
    const double u = 1 - t;
    return Eigen::Vector2d((u * u * u * p0 + 3 * u * u * t * p1 +
                            3 * u * t * t * p2 + t * t * t * p3) *
                           unit);
  };
  const std::vector<Eigen::Vector2d>& poly = svg.petal.left;
  ASSERT_GT(poly.size(), 4u);
  EXPECT_LT((poly.front() - curve(0)).norm(), 1e-12);
  EXPECT_LT((poly.back() - curve(1)).norm(), 1e-12);
  auto distance_to_polyline = [&](const Eigen::Vector2d& q) {
    double best = 1e300;
    for (size_t i = 1; i < poly.size(); ++i) {
      const Eigen::Vector2d d = poly[i] - poly[i - 1];
      const double t =
          std::clamp((q - poly[i - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (poly[i - 1] + t * d - q).norm());
    }
    return best;
  };
  std::vector<Eigen::Vector2d> samples;
  double worst = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    samples.push_back(curve(k / 4000.0));
    worst = std::max(worst, distance_to_polyline(samples.back()));
  }
  EXPECT_LE(worst, 0.1 * unit);
  for (const Eigen::Vector2d& q : poly) {  // every point is on the curve
    double best = 1e300;
    for (size_t i = 1; i < samples.size(); ++i) {
      const Eigen::Vector2d d = samples[i] - samples[i - 1];
      const double t =
          std::clamp((q - samples[i - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (samples[i - 1] + t * d - q).norm());
    }
    EXPECT_LT(best, 0.001 * unit);
  }
  // The petal from the flattened curve and from a dense sampling of it: the
  // vertices agree within the tolerance (plus the shift of arc-length
  // fractions between the chords and the curve, a fraction of it).
  std::ostringstream dense_json;
  dense_json.precision(17);
  dense_json << "[";
  for (int k = 0; k <= 1000; ++k) {
    const Eigen::Vector2d q = curve(k / 1000.0);
    dense_json << (k ? ", [" : "[") << q.x() << ", " << q.y() << "]";
  }
  dense_json << "]";
  s = ParseFlowerDescription(head + dense_json.str() + "}}", dir + "/e.json",
                             &dense);
  ASSERT_TRUE(s.ok()) << s.message();
  const double d = MaxVertexDistance(Mesh(svg), Mesh(dense));
  EXPECT_GT(d, 0.0);  // it is a different polyline
  EXPECT_LT(d, 2 * 0.1 * unit);
}

// An outline drawn as an editor draws it, with a straight style as one long
// segment: the outline is split into short edges before the inflation, so the
// pistil is as thick as it is wide, not a fin spanning the style's length.
TEST(FlowerSvgStrokes, PistilOutlineWithLongEdgesInflatesToItsWidth) {
  PistilShape shape;
  shape.outline = {{0, 0},
                   {0.0017, 0.002},
                   {0.0006, 0.0045},
                   {0.0006, 0.023},
                   {0.0012, 0.0245},
                   {0, 0.026},
                   {-0.0012, 0.0245},
                   {-0.0006, 0.023},
                   {-0.0006, 0.0045},
                   {-0.0017, 0.002}};
  const std::vector<Eigen::Vector2d> dense = PistilOutline(shape, 40);
  EXPECT_GE(dense.size(), 40u);
  EXPECT_EQ(dense.front(), shape.outline.front());
  const TriangleMesh mesh = PistilMesh(shape, OrganResolution());
  double depth = 0.0, width = 0.0;
  for (const Eigen::Vector3f& p : mesh.positions) {
    depth = std::max(depth, std::abs(static_cast<double>(p.y())));
    width = std::max(width, std::abs(static_cast<double>(p.x())));
  }
  EXPECT_NEAR(width, 0.0017, 1e-6);
  EXPECT_LT(depth, 1.2 * 0.0017) << "a fin, not a pistil";
}

std::string ErrorOf(const std::string& dir,
                    const std::string& field_json,
                    const std::string& file = "d.json") {
  FlowerDescription d;
  const Status s = ParseFlowerDescription(
      "{\"formula\": \"* K5 C5 A5 G1\", " + field_json + "}", dir + "/" + file,
      &d);
  EXPECT_FALSE(s.ok()) << field_json;
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.message();
  return s.message();
}

TEST(FlowerSvgStrokes, BadReferencesNameTheFieldAndTheReference) {
  const std::string dir = testing::TempDir("flower_svg_errors");
  Write(dir + "/organs.svg", kSvg);
  Write(dir + "/noscale.svg",
        "<svg xmlns='http://www.w3.org/2000/svg'><path id='left' d='M0 0 L1 "
        "1'/></svg>");
  Write(dir + "/broken.svg", "<svg data-scale='1'><path id='a' d='M0 0 L1 1'>");
  const std::string prefix = dir + "/d.json: field '";
  // Missing file.
  std::string m = ErrorOf(dir, R"("petal": {"vein": "missing.svg#v"})");
  EXPECT_EQ(m.rfind(prefix + "petal.vein': 'missing.svg#v': ", 0), 0u) << m;
  EXPECT_NE(m.find("missing.svg: cannot open"), std::string::npos) << m;
  // Missing id: the brief's exact form.
  m = ErrorOf(
      dir,
      R"("petal": {"left": "organs.svg#nope", "right": [[0, 0], [0, 1]]})");
  EXPECT_EQ(m, prefix +
                   "petal.left': 'organs.svg#nope': no element with id "
                   "'nope'");
  // Elements that are not strokes: a rect, two subpaths, a dot.
  m = ErrorOf(dir, R"("stamen": {"filament": "organs.svg#box"})");
  EXPECT_EQ(m.rfind(prefix + "stamen.filament': 'organs.svg#box': <rect> id "
                             "'box' (line ",
                    0),
            0u)
      << m;
  EXPECT_NE(m.find("is not a stroke"), std::string::npos) << m;
  m = ErrorOf(dir, R"("stamen": {"anther": "organs.svg#two"})");
  EXPECT_NE(m.find("field 'stamen.anther': 'organs.svg#two': id 'two' names 2 "
                   "lines"),
            std::string::npos)
      << m;
  m = ErrorOf(dir, R"("pistil": {"outline": "organs.svg#dot"})");
  EXPECT_NE(m.find("field 'pistil.outline': 'organs.svg#dot': <path> id 'dot'"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("fewer than two distinct points"), std::string::npos) << m;
  // No data-scale: refused, as the sketch reader does.
  m = ErrorOf(dir, R"("stamen": {"filament": "noscale.svg#left"})");
  EXPECT_NE(m.find("field 'stamen.filament': 'noscale.svg#left': "),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("no scale: give a data-scale attribute"), std::string::npos)
      << m;
  // Malformed XML, a reference without an id, not an SVG file, a
  // cross-section drawn right to left.
  m = ErrorOf(dir, R"("stamen": {"filament": "broken.svg#a"})");
  EXPECT_NE(m.find("'broken.svg#a': "), std::string::npos) << m;
  EXPECT_NE(m.find("not well-formed XML"), std::string::npos) << m;
  m = ErrorOf(dir, R"("stamen": {"filament": "organs.svg"})");
  EXPECT_NE(m.find("expected \"FILE.svg#ID\""), std::string::npos) << m;
  m = ErrorOf(dir, R"("stamen": {"filament": "d.json#x"})");
  EXPECT_NE(m.find("not an .svg file"), std::string::npos) << m;
  m = ErrorOf(
      dir,
      R"("petal": {"strokes": [{"direction": "along", "points": "organs.svg#anther"}]})");
  EXPECT_NE(m.find("field 'petal.strokes[0].points': 'organs.svg#anther': a "
                   "cross-section stroke is drawn from left to right"),
            std::string::npos)
      << m;
  // Strings are only strokes: a receptacle profile stays an array.
  m = ErrorOf(dir, R"("receptacle": {"profile": "organs.svg#vein"})");
  EXPECT_NE(m.find("field 'receptacle.profile'"), std::string::npos) << m;
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
