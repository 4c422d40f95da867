#include "plantkit/data_formats/plant_graph_json.h"

#include <gtest/gtest.h>

#include "common/test_util.h"
#include "plantkit/data_formats/species.h"

namespace plantkit {
namespace {

// A small plant with every field set: radii, labels, features, a user type,
// two branches on one node.
PlantGraph SamplePlant() {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.02);
  g.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0.01, 0.0, 0.3), 0.015);
  g.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0.0, 0.01, 0.6), 0.01);
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(0.2, 0.0, 0.4), 0.005,
            BranchType::kMainBranch);
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(-0.2, 0.1, 0.45), 0.0,
            BranchType::kMainBranch);
  g.AddNode(3, EdgeType::kSuccessor, Eigen::Vector3d(1.0 / 3.0, 1e-17, 0.5),
            0.004, static_cast<BranchType>(101));
  g.mutable_node(1).label = "E12";
  g.mutable_node(3).features["NFe"] = "4";
  g.mutable_node(3).features["note"] = "bud \"scar\"";
  return g;
}

void ExpectSamePlant(const PlantGraph& a, const PlantGraph& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    const PlantNode& x = a.node(i);
    const PlantNode& y = b.node(i);
    EXPECT_EQ(x.position, y.position) << i;  // bit-exact
    EXPECT_EQ(x.radius, y.radius) << i;
    EXPECT_EQ(x.parent, y.parent) << i;
    EXPECT_EQ(x.edge, y.edge) << i;
    EXPECT_EQ(x.branch_type, y.branch_type) << i;
    EXPECT_EQ(x.label, y.label) << i;
    EXPECT_EQ(x.features, y.features) << i;
  }
}

TEST(PlantGraphJson, RoundTripIsExact) {
  const PlantGraph g = SamplePlant();
  const std::string path = testing::TempDir("plant_graph_json") + "/p.json";
  ASSERT_TRUE(WritePlantGraphJson(path, g).ok());
  PlantGraph back;
  Status s = ReadPlantGraphJson(path, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ExpectSamePlant(g, back);
  EXPECT_EQ(back.Axes().size(), 3u);
}

TEST(PlantGraphJson, LayoutHasFormatVersionAndNamedFields) {
  std::string text;
  ASSERT_TRUE(PlantGraphToJson(SamplePlant(), &text, -1).ok());
  EXPECT_NE(text.find("\"format\":\"plantkit.plant_graph\""),
            std::string::npos);
  EXPECT_NE(text.find("\"version\":1"), std::string::npos);
  EXPECT_NE(text.find("\"edge\":\"branch\""), std::string::npos);
  EXPECT_NE(text.find("\"branch_type\":\"user_101\""), std::string::npos);
}

TEST(PlantGraphJson, MinimalHandWrittenFile) {
  const std::string text = R"({"format": "plantkit.plant_graph", "version": 1,
    "nodes": [{"position": [0, 0, 0], "parent": -1},
              {"position": [0, 0, 1], "parent": 0},
              {"position": [1, 0, 1], "parent": 0, "edge": "+",
               "branch_type": "main_branch"}]})";
  PlantGraph g;
  Status s = ParsePlantGraphJson(text, "m.json", &g);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(g.size(), 3);
  EXPECT_EQ(g.node(2).edge, EdgeType::kBranch);
  EXPECT_EQ(g.node(1).radius, 0.0);
  EXPECT_DOUBLE_EQ(g.TotalLength(), 1.0 + std::sqrt(2.0));
}

TEST(PlantGraphJson, ErrorsNameFieldOrLine) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"{\n\"format\": \"plantkit.plant_graph\",\n\"version\": 1,,\n}",
       "p.json:3: JSON syntax error"},
      {R"({"format": "x", "version": 1, "nodes": []})",
       "p.json: format: must be \"plantkit.plant_graph\" (not a plantkit "
       "plant graph)"},
      {R"({"format": "plantkit.plant_graph", "version": 3, "nodes": []})",
       "p.json: version: 3 out of range (this reader reads 1 and 2)"},
      {R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [
        {"position": [0,0,0], "parent": -1}, {"position": [0,0,1], "parent": 1}]})",
       "p.json: nodes[1].parent: 1 is not before node 1"},
      {R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [
        {"position": [0,0,0], "parent": -1}, {"position": [0,0,1], "parent": 0},
        {"position": [0,1,1], "parent": 0}]})",
       "p.json: nodes[2].parent: node 0 already has a successor (node 1)"},
      {R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [
        {"position": [0,0], "parent": -1}]})",
       "p.json: nodes[0].position: must be an array of 3 numbers"},
      {R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [
        {"position": [0,0,0], "parent": -1, "radius": -1}]})",
       "p.json: nodes[0].radius: must be finite and >= 0"},
      {R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [
        {"position": [0,0,0], "parent": -1, "branch_type": "stem"}]})",
       "p.json: nodes[0].branch_type: unknown branch type"},
  };
  for (const Case& c : cases) {
    PlantGraph g;
    Status s = ParsePlantGraphJson(c.text, "p.json", &g);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.text;
    EXPECT_EQ(s.message(), c.message) << c.text;
  }
}

// Found by the fuzzer: a number that overflows a double made the JSON library
// throw.
TEST(PlantGraphJson, NumberOverflowIsInvalidInput) {
  PlantGraph graph;
  const Status s = ParsePlantGraphJson("66e666e6", "big.json", &graph);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.ToString();
  EXPECT_NE(s.message().find("big.json"), std::string::npos) << s.message();
  Species species;
  const Status t = ParseSpecies("{\"name\": 1e999}", "s.json", &species);
  EXPECT_EQ(t.code(), StatusCode::kInvalidInput) << t.ToString();
}

// Measured vs interpolated positions and measured radii survive a round
// trip; files without the fields read as measured positions, unknown radii.
TEST(PlantGraphJson, PositionSourceAndRadiusMeasuredRoundTrip) {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.01);
  g.mutable_node(0).radius_source = ValueSource::kMeasured;
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.1});
  g.mutable_node(1).position_source = PositionSource::kInterpolated;
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 0.2});
  g.AddNode(2, EdgeType::kSuccessor, {0, 0, 0.3});
  g.mutable_node(3).position_source = PositionSource::kExtrapolated;
  std::string text;
  ASSERT_TRUE(PlantGraphToJson(g, &text).ok());
  PlantGraph back;
  ASSERT_TRUE(ParsePlantGraphJson(text, "rt.json", &back).ok());
  for (int i = 0; i < g.size(); ++i) {
    EXPECT_EQ(back.node(i).position_source, g.node(i).position_source) << i;
    EXPECT_EQ(back.node(i).radius_source, g.node(i).radius_source) << i;
  }
  const Status bad = ParsePlantGraphJson(
      R"({"format": "plantkit.plant_graph", "version": 1, "nodes": [)"
      R"({"id": 0, "position": [0,0,0], "parent": -1, "position_source": "guessed"}]})",
      "bad.json", &back);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidInput);
  EXPECT_NE(bad.message().find("nodes[0].position_source"), std::string::npos)
      << bad.message();
}

}  // namespace
}  // namespace plantkit
