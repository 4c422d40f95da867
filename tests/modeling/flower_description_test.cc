#include "plantkit/modeling/flower/flower_description.h"

#include <gtest/gtest.h>

#include "common/test_util.h"

namespace plantkit {
namespace flower {
namespace {

std::string Error(const std::string& json) {
  FlowerDescription d;
  const Status s = ParseFlowerDescription(json, "f.json", &d);
  EXPECT_FALSE(s.ok()) << json;
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  return s.message();
}

TEST(FlowerDescription, WhorlsAndShapesReadFromJson) {
  FlowerDescription d;
  const Status s = ParseFlowerDescription(R"({
    "name": "test", "symmetry": "bilateral", "ovary": "half-inferior",
    "whorls": [{"organ": "sepal", "count": 4},
               {"organ": "petal", "layout": "free", "positions": [[0.5, 0], [0.5, 180]]},
               {"organ": "stamen", "layout": "indefinite", "organ_radius": 0.05, "min_count": 7},
               {"organ": "pistil", "count": 2, "connate": true}],
    "petal": {"length": 0.02, "strokes": [{"direction": "along", "points": [[0, 0], [1, 0.003]]}]},
    "stamen": {"filament": [[0, 0], [0.002, 0.01]]},
    "seed": 42})",
                                          "t.json", &d);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(d.name, "test");
  EXPECT_EQ(d.diagram.symmetry, Symmetry::kBilateral);
  EXPECT_EQ(d.diagram.ovary, OvaryPosition::kHalfInferior);
  ASSERT_EQ(d.diagram.whorls.size(), 4u);
  EXPECT_EQ(d.diagram.whorls[1].positions.size(), 2u);
  EXPECT_EQ(d.diagram.whorls[2].min_count, 7);
  EXPECT_DOUBLE_EQ(d.petal.length, 0.02);
  ASSERT_EQ(d.petal.strokes.size(), 1u);
  EXPECT_EQ(d.petal.strokes[0].direction,
            CrossSectionStroke::Direction::kAlong);
  EXPECT_EQ(d.stamen.filament.size(), 2u);
  EXPECT_EQ(d.seed, 42u);
}

TEST(FlowerDescription, DescribeRoundTrips) {
  FlowerDescription a;
  ASSERT_TRUE(FlowerDescriptionFromFormula("↑ K(5) C(5)_A5 ^G(3)", &a).ok());
  a.petal.noise = 0.001;
  const std::string json = FlowerDescriptionToJson(a);
  FlowerDescription b;
  const Status s = ParseFlowerDescription(json, "round.json", &b);
  ASSERT_TRUE(s.ok()) << s.message() << "\n" << json;
  EXPECT_EQ(FlowerDescriptionToJson(b), json);
  EXPECT_EQ(b.diagram.whorls[2].adnate_to, 1);
  EXPECT_EQ(b.diagram.ovary, OvaryPosition::kInferior);
}

TEST(FlowerDescription, ErrorsNameTheField) {
  EXPECT_NE(Error(R"({"formula": "K5 C5", "petal": {"width": 0}})")
                .find("f.json: field 'petal.width'"),
            std::string::npos);
  EXPECT_NE(Error(R"({"formula": "K5 Q5"})").find("field 'formula': column 4"),
            std::string::npos);
  EXPECT_NE(Error(R"({"whorls": [{"organ": "petal", "count": 2.5}]})")
                .find("'whorls[0].count': must be an integer"),
            std::string::npos);
  EXPECT_NE(
      Error(R"({"whorls": [{"organ": "leaf"}]})").find("'whorls[0].organ'"),
      std::string::npos);
  EXPECT_NE(Error(R"({"whorls": [{"organ": "petal", "count": 0}]})")
                .find("'whorls[0].count'"),
            std::string::npos);
  EXPECT_NE(Error(R"({"formula": "K5", "whorls": []})").find("'whorls'"),
            std::string::npos);
  EXPECT_NE(
      Error(
          R"({"formula": "K5", "petal": {"strokes": [{"points": [[0, 0]]}]}})")
          .find("'petal.strokes[0].points'"),
      std::string::npos);
  EXPECT_NE(Error(R"({"formula": "K5", "stamen": {"filament": [[0, "a"]]}})")
                .find("'stamen.filament[0]'"),
            std::string::npos);
  EXPECT_NE(
      Error(R"({"formula": "K5", "colour": 1})").find("'colour': unknown key"),
      std::string::npos);
  EXPECT_NE(Error(R"({"formula": "K5", "regions": [0.5, 0.2, 0.7, 0.9]})")
                .find("'regions[1]'"),
            std::string::npos);
  EXPECT_NE(
      Error(R"({"formula": "K5", "receptacle": {"profile": [[0, 0], [0, 1]]}})")
          .find("'receptacle.profile'"),
      std::string::npos);
  EXPECT_NE(Error("{\n\"formula\": \n}").find("f.json:3:1: JSON"),
            std::string::npos);
  EXPECT_NE(Error("[1, 2]").find("must be an object"), std::string::npos);
  EXPECT_NE(Error("{}").find("'formula': missing"), std::string::npos);
  FlowerDescription d;
  EXPECT_EQ(ReadFlowerDescription("/nonexistent/f.json", &d).code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
