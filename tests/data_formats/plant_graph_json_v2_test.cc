// PlantGraph JSON version 2: stable ids after edits, typed attributes, organs
// and MTG complexes round-trip; a plain graph is still written as version 1.
#include <gtest/gtest.h>

#include <cmath>

#include "plantkit/data_formats/plant_graph_json.h"

namespace plantkit {
namespace {

PlantGraph EditedPlant() {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.02);
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.3}, 0.015);
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 0.6});
  g.AddNode(1, EdgeType::kBranch, {0.2, 0, 0.4}, 0.0, BranchType::kMainBranch);
  PlantNode mid;
  mid.position = {0, 0, 0.45};
  mid.label = "split";
  g.SplitInternode(NodeId(2), mid);  // id 4, index 2
  g.RemoveSubtree(NodeId(3));        // ids now 0 1 4 2
  g.mutable_node(NodeId(1)).radius_source = ValueSource::kMeasured;
  g.mutable_node(NodeId(1)).measured_length = 0.31;
  g.mutable_node(NodeId(4)).inclination = 1.2;
  g.mutable_node(NodeId(4)).azimuth = -0.5;
  PlantComplex plant;
  plant.scale = 1;
  plant.label = "P1";
  const int p = g.AddComplex(plant);
  PlantComplex unit;
  unit.scale = 2;
  unit.label = "U1";
  unit.complex = p;
  unit.features["year"] = "1994";
  unit.position = Eigen::Vector3d(0.01, -0.02, 0.3);  // its own XX YY ZZ
  unit.radius = 0.0125;
  const int u = g.AddComplex(unit);
  for (int i = 0; i < g.size(); ++i) g.mutable_node(i).complex = u;
  Organ leaf;
  leaf.type = OrganType::kLeaf;
  leaf.node = NodeId(4);
  leaf.position = {0, 0, 0.45};
  leaf.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  leaf.length = 0.08;
  leaf.width = 0.04;
  leaf.size_source = ValueSource::kMeasured;
  leaf.pose_source = ValueSource::kMeasured;
  leaf.tip = Eigen::Vector3d(0.07, 0, 0.47);
  leaf.width_point = Eigen::Vector3d(0.03, 0.02, 0.46);
  leaf.normal = Eigen::Vector3d(0, 0, 1);
  leaf.inclination = 0.28;
  leaf.azimuth = 0.0;
  leaf.roll = 0.1;
  leaf.stage = "mature";
  leaf.label = "L1";
  leaf.template_name = "apple_leaf";
  leaf.features["petiole"] = "2.1";
  g.AddOrgan(leaf);
  Organ flower;
  flower.type = OrganType::kFlower;
  flower.node = NodeId(2);
  flower.position = {0, 0, 0.6};
  const OrganId removed = g.AddOrgan(flower);
  g.RemoveOrgan(removed);
  g.AddOrgan(flower);  // organ ids 0 and 2
  return g;
}

TEST(PlantGraphJsonV2, EditedPlantRoundTripsExactly) {
  const PlantGraph g = EditedPlant();
  std::string text;
  ASSERT_TRUE(PlantGraphToJson(g, &text).ok());
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  PlantGraph back;
  const Status s = ParsePlantGraphJson(text, "p.json", &back);
  ASSERT_TRUE(s.ok()) << s.message();
  std::string why;
  EXPECT_TRUE(back.SameAs(g, &why)) << why;
  EXPECT_EQ(back.index_of(NodeId(4)), 2);
  ASSERT_EQ(back.organ_ids().size(), 2u);
  EXPECT_EQ(back.organ_ids()[1], OrganId(2));
  // And it writes the same text again.
  std::string again;
  ASSERT_TRUE(PlantGraphToJson(back, &again).ok());
  EXPECT_EQ(again, text);
}

TEST(PlantGraphJsonV2, PlainGraphStaysVersion1) {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.02);
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.3});
  std::string text;
  ASSERT_TRUE(PlantGraphToJson(g, &text, -1).ok());
  EXPECT_EQ(text,
            "{\"format\":\"plantkit.plant_graph\",\"nodes\":[{\"branch_type\":"
            "\"trunk\",\"edge\":\"successor\",\"features\":{},\"id\":0,"
            "\"label\":\"\",\"parent\":-1,\"position\":[0.0,0.0,0.0],"
            "\"radius\":0.02},{\"branch_type\":\"trunk\",\"edge\":"
            "\"successor\",\"features\":{},\"id\":1,\"label\":\"\",\"parent\":"
            "0,\"position\":[0.0,0.0,0.3],\"radius\":0.0}],\"units\":\"m\","
            "\"version\":1}\n");
}

TEST(PlantGraphJsonV2, BadVersion2FieldsNameTheField) {
  struct Case {
    const char* json;
    const char* message;
  } cases[] = {
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"position": [0,0,0], "parent": -1}]})",
       "p.json: nodes[0].id: missing (version 2 gives every node its id)"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 5, "position": [0,0,0], "parent": -1},
        {"id": 5, "position": [0,0,1], "parent": 5}]})",
       "p.json: nodes[1].id: 5 is used twice"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 5, "position": [0,0,0], "parent": -1},
        {"id": 3, "position": [0,0,1], "parent": 4}]})",
       "p.json: nodes[1].parent: 4 is not before node 1"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 99999999, "position": [0,0,0], "parent": -1}]})",
       "p.json: nodes[0].id: 99999999 out of range (ids are below 1048585 for "
       "this many nodes)"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1, "inclination": "up"}]})",
       "p.json: nodes[0].inclination: must be a finite number"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "organs": [{"type": "leaf", "node": 3, "position": [0,0,0]}]})",
       "p.json: organs[0].node: must be the id of a node of the graph"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "organs": [{"type": "petal", "node": 0, "position": [0,0,0]}]})",
       "p.json: organs[0].type: must be one of leaf, leaflet, bud, flower, "
       "fruit, inflorescence, other"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "organs": [{"type": "leaf", "node": 0, "position": [0,0,0],
                    "orientation": [2, 0, 0, 0]}]})",
       "p.json: organs[0].orientation: must be a unit quaternion"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "organs": [{"type": "leaf", "node": 0, "position": [0,0,0],
                    "length": -1}]})",
       "p.json: organs[0].length: must be a finite number >= 0 (m)"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1, "complex": 0}]})",
       "p.json: nodes[0].complex: 0 out of range (0 complexes)"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "complexes": [{"scale": 1, "label": "P1", "radius": -2}]})",
       "p.json: complexes[0].radius: must be a finite number >= 0 (m)"},
      {R"({"format": "plantkit.plant_graph", "version": 2, "nodes": [
        {"id": 0, "position": [0,0,0], "parent": -1}],
        "complexes": [{"scale": 1, "label": "P1", "position": [0, 1]}]})",
       "p.json: complexes[0].position: must be an array of 3 finite numbers"},
  };
  for (const Case& c : cases) {
    PlantGraph g;
    const Status s = ParsePlantGraphJson(c.json, "p.json", &g);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.json;
    EXPECT_EQ(s.message(), c.message) << c.json;
  }
}

}  // namespace
}  // namespace plantkit
