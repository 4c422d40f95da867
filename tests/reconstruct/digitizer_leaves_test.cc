// Leaf records of the digitizer text format: read, reconstructed onto the
// node pressed last, round-tripped through JSON; bad records name the line;
// files without leaves read as before.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/reconstruct/measurement_regulation.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {
namespace {

// A trunk of three nodes with a leaf on node 1 (base, tip, width) and one on
// node 2 (base with stylus angles and tip only), then a branch.
const char kSession[] =
    "# units: cm\n"
    "0 0 0\n"
    "0 0 10\n"
    "leaf 0 0 10 0 0 0\n"
    "LEAF_TIP 6 0 13\n"
    "leaf_width 3 2 11.5  # margin\n"
    "0 0 20\n"
    "leaf 0 0 20 10.5 -20 5\n"
    "leaf_tip 0 -5 15\n"
    "0 0 20.1\n"
    "0 0.5 15\n"
    "5 0 16\n";

TEST(DigitizerLeaves, ParseKeepsPointsAndLeaves) {
  DigitizerRecording r;
  const Status s = ParseDigitizerText(kSession, "s.txt", &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(r.points.size(), 6u);
  ASSERT_EQ(r.leaves.size(), 2u);
  EXPECT_EQ(r.leaves[0].after_points, 2);
  EXPECT_TRUE(r.leaves[0].has_tip && r.leaves[0].has_width_point);
  EXPECT_EQ(r.leaves[0].tip, Eigen::Vector3d(0.06, 0, 0.13));
  EXPECT_EQ(r.leaves[1].after_points, 3);
  EXPECT_TRUE(r.leaves[1].has_angles);
  EXPECT_EQ(r.leaves[1].angles_deg, Eigen::Vector3d(10.5, -20, 5));
  EXPECT_FALSE(r.leaves[1].has_width_point);
  // Writing and reading again gives the same records.
  std::ostringstream out;
  ASSERT_TRUE(WriteDigitizerText(out, r).ok());
  DigitizerRecording back;
  ASSERT_TRUE(ParseDigitizerText(out.str(), "w.txt", &back).ok());
  ASSERT_EQ(back.leaves.size(), 2u);
  EXPECT_EQ(back.leaves[1].after_points, 3);
  EXPECT_TRUE(back.leaves[0].tip.isApprox(r.leaves[0].tip, 1e-12));
}

TEST(DigitizerLeaves, UndoCancelsLeafRecordsLastFirst) {
  DigitizerRecording r;
  ASSERT_TRUE(ParseDigitizerText("0 0 0\n0 0 1\nleaf 0 0 1\nleaf_tip 1 0 1\n"
                                 "leaf_width 0 1 1\n# undo\n# undo\n",
                                 "u.txt", &r)
                  .ok());
  ASSERT_EQ(r.leaves.size(), 1u);
  EXPECT_FALSE(r.leaves[0].has_tip);
  EXPECT_FALSE(r.leaves[0].has_width_point);
  ASSERT_TRUE(ParseDigitizerText("0 0 0\n0 0 1\nleaf 0 0 1\n# undo\n# undo\n",
                                 "u.txt", &r)
                  .ok());
  EXPECT_TRUE(r.leaves.empty());
  EXPECT_EQ(r.points.size(), 1u);
}

TEST(DigitizerLeaves, LeavesGoOnTheNodePressedLast) {
  DigitizerRecording r;
  ASSERT_TRUE(ParseDigitizerText(kSession, "s.txt", &r).ok());
  PlantGraph g;
  const Status s = PlantGraphFromDigitizer(r, {}, &g);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(g.num_organs(), 2);
  const Organ& a = g.organ(OrganId(0));
  const Organ& b = g.organ(OrganId(1));
  // Bearers: the nodes at 10 and 20 cm (the branch's split at 15 cm comes
  // before the 20 cm node in the index order).
  EXPECT_EQ(g.index_of(a.node), 1);
  EXPECT_EQ(g.node(b.node).position, Eigen::Vector3d(0, 0, 0.2));
  EXPECT_EQ(g.index_of(b.node), 3);
  // Leaf a: midrib (6, 0, 3) cm, margin point 2 cm... from the midrib line.
  EXPECT_NEAR(a.length, std::sqrt(0.06 * 0.06 + 0.03 * 0.03), 1e-12);
  EXPECT_NEAR(*a.inclination, std::atan2(3.0, 6.0), 1e-12);
  const Eigen::Vector3d axis = Eigen::Vector3d(6, 0, 3).normalized();
  const Eigen::Vector3d w(3, 2, 1.5);
  EXPECT_NEAR(a.width, 2 * 0.01 * (w - w.dot(axis) * axis).norm(), 1e-12);
  ASSERT_TRUE(a.normal.has_value());
  EXPECT_GT(a.normal->z(), 0.0);
  EXPECT_NEAR(a.normal->dot(axis), 0.0, 1e-12);
  // Leaf b hangs down at 45 degrees, roll from the stylus.
  EXPECT_NEAR(*b.inclination, -M_PI / 4, 1e-12);
  EXPECT_NEAR(*b.roll, 5.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(b.width, 0.0);
  // JSON keeps every leaf field.
  std::string text;
  ASSERT_TRUE(PlantGraphToJson(g, &text).ok());
  PlantGraph back;
  ASSERT_TRUE(ParsePlantGraphJson(text, "g.json", &back).ok());
  std::string why;
  EXPECT_TRUE(back.SameAs(g, &why)) << why;
}

TEST(DigitizerLeaves, FilesWithoutLeavesReadAsBefore) {
  DigitizerRecording r;
  ASSERT_TRUE(
      ParseDigitizerText("0 0 0\n0 0 1\n0 0 2 10 20 30\n", "o.txt", &r).ok());
  EXPECT_EQ(r.points.size(), 3u);
  EXPECT_TRUE(r.leaves.empty());
  std::ostringstream out;
  ASSERT_TRUE(WriteDigitizerText(out, r).ok());
  EXPECT_EQ(out.str().find("leaf"), std::string::npos);
}

TEST(DigitizerLeaves, BadLeafRecordsNameTheLine) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"leaf 0 0 0\n",
       "b.txt:1: a leaf before any node (digitize the node "
       "that bears it first)"},
      {"0 0 0\nleaf_tip 1 0 0\n",
       "b.txt:2: leaf_tip without a leaf before it (a 'leaf' line gives the "
       "base first)"},
      {"0 0 0\nleaf 0 0 0\nleaf_width 0 1 0\nleaf_tip 1 0 0\n",
       "b.txt:4: leaf_tip after leaf_width (order: leaf, leaf_tip, "
       "leaf_width)"},
      {"0 0 0\nleaf 0 0 0 nan 0 0\n", "b.txt:2: non-finite number 'nan'"},
      {"0 0 0\nleaf 0 0 0 1 2\n",
       "b.txt:2: leaf: expected 3 or 6 numbers, got 5"},
      {"0 0 0\nleaf 0 0 0\nleaf_tip 1 0 0\nleaf_tip 2 0 0\n",
       "b.txt:4: leaf_tip twice for the leaf of line 2"},
  };
  for (const Case& c : cases) {
    DigitizerRecording r;
    const Status s = ParseDigitizerText(c.text, "b.txt", &r);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.text;
    EXPECT_EQ(s.message(), c.message) << c.text;
  }
  // A tip on its base is refused by the regulation, naming the line.
  DigitizerRecording r;
  ASSERT_TRUE(
      ParseDigitizerText("0 0 0\nleaf 0 0 0\nleaf_tip 0 0 0\n", "t.txt", &r)
          .ok());
  PlantGraph g;
  const Status s = PlantGraphFromDigitizer(r, {}, &g);
  EXPECT_EQ(s.message(), "t.txt:3: the leaf tip is on its base");
}

TEST(DigitizerLeaves, LiveLeafPressesUndoLikeAReplay) {
  MeasurementRegulation live;
  ASSERT_TRUE(live.AddPoint({0, 0, 0}, 0, nullptr).ok());
  ASSERT_TRUE(live.AddPoint({0, 0, 0.1}, 0, nullptr).ok());
  PressOutcome o;
  ASSERT_TRUE(
      live.AddLeafPoint(PressKind::kLeafBase, {0, 0, 0.1}, nullptr, 0, "", &o)
          .ok());
  EXPECT_EQ(o.node, 1);
  ASSERT_TRUE(
      live.AddLeafPoint(PressKind::kLeafTip, {0.05, 0, 0.1}, nullptr, 0, "", &o)
          .ok());
  EXPECT_NEAR(o.distance, 0.05, 1e-12);
  EXPECT_EQ(o.ToString(), "tip of leaf 0, midrib 5.00 cm, inclination 0.0 deg");
  ASSERT_TRUE(live.Undo().ok());
  EXPECT_FALSE(live.graph().organ(OrganId(0)).tip.has_value());
  ASSERT_TRUE(live.Undo().ok());
  EXPECT_EQ(live.graph().num_organs(), 0);
  // A tip right after a node press has no leaf to complete.
  const Status s = live.AddLeafPoint(PressKind::kLeafTip, {0.05, 0, 0.1},
                                     nullptr, 7, "", &o);
  EXPECT_EQ(s.message(),
            "line 7: leaf tip without a leaf (press the leaf's base first)");
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

TEST(DigitizerLeaves, SessionToJsonToMtgKeepsTheLeaves) {
  DigitizerRecording r;
  ASSERT_TRUE(ParseDigitizerText(kSession, "s.txt", &r).ok());
  PlantGraph g;
  ASSERT_TRUE(PlantGraphFromDigitizer(r, {}, &g).ok());
  std::string json;
  ASSERT_TRUE(PlantGraphToJson(g, &json).ok());
  PlantGraph from_json;
  ASSERT_TRUE(ParsePlantGraphJson(json, "g.json", &from_json).ok());
  const std::string mtg = MtgToString(from_json);
  EXPECT_NE(mtg.find("# plantkit: organ_classes=L:leaf"), std::string::npos);
  MtgDocument doc;
  Status s = ParseMtg(mtg, "g.mtg", &doc);
  ASSERT_TRUE(s.ok()) << s.message() << "\n" << mtg;
  PlantGraph back;
  PlantFromMtgSummary summary;
  s = PlantGraphFromMtg(doc, PlantFromMtgOptions(), &back, &summary);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(summary.organs, 2);
  ASSERT_EQ(back.size(), g.size());  // leaves are not nodes
  ASSERT_EQ(back.num_organs(), 2);
  const std::vector<OrganId> a = g.organ_ids(), b = back.organ_ids();
  for (size_t k = 0; k < a.size(); ++k) {
    const Organ& x = g.organ(a[k]);
    const Organ& y = back.organ(b[k]);
    EXPECT_EQ(y.type, OrganType::kLeaf);
    // The MTG lists a node's branches before its successor, so indices may
    // differ: compare the bearers by position.
    EXPECT_LT((g.node(x.node).position - back.node(y.node).position).norm(),
              1e-9);
    EXPECT_LT((x.position - y.position).norm(), 1e-9);
    ASSERT_TRUE(y.tip.has_value());
    EXPECT_LT((*x.tip - *y.tip).norm(), 1e-9);
    // The MTG keeps lengths to its written precision (4 decimals in mm).
    EXPECT_NEAR(x.length, y.length, 1e-7);
    EXPECT_NEAR(x.width, y.width, 1e-7);
    EXPECT_NEAR(*x.inclination, *y.inclination, 1e-7);
  }
  // The organ classes of a file can also be named by the caller.
  PlantFromMtgOptions as_nodes;
  as_nodes.organ_classes["L"] = OrganType::kFlower;
  ASSERT_TRUE(PlantGraphFromMtg(doc, as_nodes, &back, &summary).ok());
  EXPECT_EQ(back.organ(back.organ_ids()[0]).type, OrganType::kFlower);
}

}  // namespace
}  // namespace plantkit
