#include "plantkit/reconstruct/plant_from_mtg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "common/test_util.h"
#include "plantkit/data_formats/mtg.h"

namespace plantkit {
namespace {

std::string Header(const std::string& classes, const std::string& features) {
  return "CODE:\tFORM-A\n"
         "CLASSES:\n"
         "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
         "$\t0\tFREE\tFREE\tIMPLICIT\n" +
         classes +
         "DESCRIPTION:\n"
         "LEFT\tRIGHT\tRELTYPE\tMAX\n"
         "FEATURES:\n"
         "NAME\tTYPE\n" +
         features + "MTG:\n";
}

Eigen::Vector3d Point(const MtgVertex& v) {
  return Eigen::Vector3d(std::stod(v.features.at("XX")),
                         std::stod(v.features.at("YY")),
                         std::stod(v.features.at("ZZ")));
}

bool HasPoint(const MtgVertex& v) {
  return v.features.count("XX") && v.features.count("YY") &&
         v.features.count("ZZ");
}

// Walks both trees from the roots, children in order (successor first, then
// branches in insertion order), and compares what a round trip must keep.
void ExpectSameTree(const PlantGraph& a,
                    const PlantGraph& b,
                    const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  int visited = 0;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    ++visited;
    const PlantNode& na = a.node(i);
    const PlantNode& nb = b.node(j);
    EXPECT_LT((na.position - nb.position).norm(), 1e-6) << what << " " << i;
    EXPECT_NEAR(na.radius, nb.radius, 1e-6) << what << " " << i;
    EXPECT_EQ(na.edge, nb.edge) << what << " " << i;
    EXPECT_EQ(na.branch_type, nb.branch_type) << what << " " << i;
    // Unlabelled nodes get the writer's labels (E1, E2, ... along the axis).
    if (!na.label.empty()) {
      EXPECT_EQ(na.label, nb.label) << what << " " << i;
    }
    EXPECT_EQ(na.features, nb.features) << what << " " << i;
    const std::vector<int> ca = a.Children(i);
    const std::vector<int> cb = b.Children(j);
    ASSERT_EQ(ca.size(), cb.size()) << what << " " << i;
    for (size_t k = 0; k < ca.size(); ++k) stack.push_back({ca[k], cb[k]});
  }
  EXPECT_EQ(visited, a.size()) << what;
}

class AgrafTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ReadMtg(testing::DataPath("mtg/agraf.mtg"), &doc_).ok());
    const Status status =
        PlantGraphFromMtg(doc_, PlantFromMtgOptions(), &graph_, &summary_);
    ASSERT_TRUE(status.ok()) << status.ToString();
  }
  MtgDocument doc_;
  PlantGraph graph_;
  PlantFromMtgSummary summary_;
};

TEST_F(AgrafTest, CountsAndInvariants) {
  std::string why;
  ASSERT_TRUE(graph_.IsValid(&why)) << why;
  EXPECT_EQ(summary_.vertices, 3479);
  EXPECT_EQ(summary_.plants, 1);
  EXPECT_EQ(summary_.plant_label, "P1");
  EXPECT_EQ(summary_.scale, 3);  // E and F carry XX YY ZZ
  // Independent counts from the document: vertices of scale 3 (E 2,971 + F
  // 23) and those with their own XX YY ZZ.
  int at_scale = 0, with_xyz = 0, branches_in_doc = 0;
  for (const MtgVertex& v : doc_.vertices) {
    if (v.scale != 3) continue;
    ++at_scale;
    if (HasPoint(v)) ++with_xyz;
    if (v.edge == MtgEdge::kBranch) ++branches_in_doc;
  }
  EXPECT_EQ(at_scale, 2994);
  EXPECT_EQ(summary_.vertices_at_scale, at_scale);
  EXPECT_EQ(summary_.with_coordinates, with_xyz);  // every digitized top kept
  EXPECT_EQ(with_xyz, 752);  // the other 84 of the 836 are units (scale 2)
  // Every node is one placed vertex, plus the root.
  EXPECT_EQ(summary_.nodes, graph_.size());
  EXPECT_EQ(graph_.size(), 1 + at_scale - summary_.unplaced);
  EXPECT_EQ(summary_.with_coordinates + summary_.interpolated +
                summary_.extrapolated + summary_.from_branch_base +
                summary_.collapsed + 1,
            graph_.size());
  // The flowers F (23 single-vertex axes without coordinates) are left out.
  int flowers_in_graph = 0;
  for (const PlantNode& n : graph_.nodes()) {
    if (!n.label.empty() && n.label[0] == 'F') ++flowers_in_graph;
  }
  EXPECT_EQ(flowers_in_graph, 0);
  EXPECT_EQ(summary_.unplaced_reasons["axis without coordinates"] +
                summary_.unplaced_reasons["borne by an axis left out"],
            summary_.unplaced);
  // Axes: the trunk plus one per '+' edge of a placed vertex.
  int placed_branches = 0;
  for (int i = 1; i < graph_.size(); ++i) {
    const int v = summary_.vertex_of_node[i];
    ASSERT_GE(v, 0);
    EXPECT_EQ(graph_.node(i).label, doc_.vertices[v].label);
    if (doc_.vertices[v].edge == MtgEdge::kBranch) ++placed_branches;
    EXPECT_EQ(graph_.node(i).edge == EdgeType::kBranch,
              doc_.vertices[v].edge == MtgEdge::kBranch)
        << i;
  }
  EXPECT_EQ(summary_.axes, 1 + placed_branches);
  EXPECT_EQ(summary_.axes, static_cast<int>(graph_.Axes().size()));
  EXPECT_LE(placed_branches, branches_in_doc);
  // Numbers of this reading (consistent with the counts above): 2,938 nodes,
  // 417 axes, 57 vertices left out (23 flowers, 34 internodes of shoots
  // without any point).
  EXPECT_EQ(graph_.size(), 2938);
  EXPECT_EQ(summary_.axes, 417);
  EXPECT_EQ(summary_.unplaced, 57);
  EXPECT_EQ(graph_.MaxBranchOrder(), 4);
  std::cout << "[ INFO     ] " << summary_.BriefReport() << "\n";
}

TEST_F(AgrafTest, RootUnitsAndTrunkPlacement) {
  // The root takes U94's XX YY ZZ (0,0,0); its radius U94's TopDia 375 in
  // tenths of mm.
  EXPECT_EQ(summary_.length_unit, "mm");
  EXPECT_EQ(summary_.diameter_feature, "TopDia");
  EXPECT_EQ(summary_.diameter_unit, "0.1mm");
  EXPECT_NE(summary_.root_origin.find("U94"), std::string::npos);
  EXPECT_TRUE(graph_.node(0).position.isZero());
  EXPECT_NEAR(graph_.node(0).radius, 0.01875, 1e-12);
  // "^/E1<<E35" carries E35's top (-19,-20,825) mm: E1..E34 split the segment
  // from the root evenly.
  const Eigen::Vector3d e35(-0.019, -0.020, 0.825);
  for (int k = 1; k <= 35; ++k) {
    ASSERT_EQ(graph_.node(k).label, "E" + std::to_string(k));
    EXPECT_NEAR((graph_.node(k).position - e35 * k / 35.0).norm(), 0.0, 1e-12)
        << k;
    EXPECT_EQ(summary_.placement[k],
              k == 35 ? MtgPlacement::kMeasured : MtgPlacement::kInterpolated);
  }
  EXPECT_NEAR(graph_.node(35).radius, 0.0165, 1e-12);  // TopDia 330
  // E36..E39 of the trunk have no point (lines 79-102): interpolated up to
  // E40's top (21,13,903) mm on line 249.
  const Eigen::Vector3d e40(0.021, 0.013, 0.903);
  int k = 35;
  for (int step = 1; step <= 5; ++step) {
    k = graph_.Successor(k);
    ASSERT_GE(k, 0);
    EXPECT_EQ(graph_.node(k).label, "E" + std::to_string(35 + step));
    EXPECT_NEAR(
        (graph_.node(k).position - (e35 + (e40 - e35) * step / 5.0)).norm(),
        0.0, 1e-12)
        << step;
    EXPECT_EQ(summary_.placement[k], step == 5 ? MtgPlacement::kMeasured
                                               : MtgPlacement::kInterpolated);
  }
  // Kept features: the label and agraf's own columns, not XX/YY/ZZ/TopDia.
  EXPECT_EQ(graph_.node(35).features.at("dist"), "825");
  EXPECT_EQ(graph_.node(35).features.at("Az1"), "2260");
  EXPECT_EQ(graph_.node(35).features.count("XX"), 0u);
  EXPECT_EQ(graph_.node(35).features.count("TopDia"), 0u);
  // Branch types from the order.
  for (const Axis& axis : graph_.Axes()) {
    EXPECT_EQ(axis.branch_type, DefaultBranchTypeForOrder(axis.order));
  }
}

TEST_F(AgrafTest, TotalLengthPreservesTheDigitizedSegments) {
  // Independently of the reconstruction: along each axis of the document
  // (chains of '<' at scale 3), the distance between consecutive tops with
  // XX YY ZZ.
  const int n = static_cast<int>(doc_.vertices.size());
  double digitized_mm = 0.0;
  int segments = 0;
  for (int v = 0; v < n; ++v) {
    if (doc_.vertices[v].scale != 3 || !HasPoint(doc_.vertices[v])) continue;
    int u = v;
    while (doc_.vertices[u].edge == MtgEdge::kSuccessor) {
      u = doc_.vertices[u].parent;
      if (HasPoint(doc_.vertices[u])) {
        digitized_mm +=
            (Point(doc_.vertices[v]) - Point(doc_.vertices[u])).norm();
        ++segments;
        break;
      }
    }
  }
  // The same stretches in the graph: from the first to the last measured
  // node of each axis, the interpolated polyline must have the same length.
  double graph_m = 0.0;
  for (const Axis& axis : graph_.Axes()) {
    int first = -1, last = -1;
    for (int k = 0; k < static_cast<int>(axis.nodes.size()); ++k) {
      if (summary_.placement[axis.nodes[k]] == MtgPlacement::kMeasured) {
        if (first < 0) first = k;
        last = k;
      }
    }
    for (int k = first + 1; first >= 0 && k <= last; ++k) {
      graph_m += graph_.InternodeLength(axis.nodes[k]);
    }
  }
  EXPECT_GT(segments, 300);
  EXPECT_NEAR(graph_m, digitized_mm / 1000.0, 1e-9);
  // The whole skeleton is longer: branch bases, leading and trailing runs.
  EXPECT_GT(graph_.TotalLength(), graph_m);
  std::cout << "[ INFO     ] agraf: digitized segments " << segments << " = "
            << digitized_mm / 1000.0
            << " m; skeleton total length = " << graph_.TotalLength() << " m\n";
}

TEST_F(AgrafTest, InternodeLengthByRankMatchesTheReferenceProfile) {
  // mtg.md §3.1: segment length / number of internodes of the range,
  // averaged by E index (mm). We average the internodes placed between
  // digitized points (measured or interpolated). The notes' reader differs
  // in details (first internode of a branch), hence 1.5 mm.
  const std::map<int, double> reference = {
      {1, 11.8},  {3, 8.9},   {5, 9.6},   {7, 13.5},  {9, 14.5},
      {11, 15.9}, {13, 17.5}, {15, 18.7}, {17, 19.7}, {19, 20.2},
      {21, 17.4}, {25, 18.0}, {29, 18.8}, {33, 14.7}, {39, 13.4}};
  std::map<int, std::pair<double, int>> sum;
  for (int i = 1; i < graph_.size(); ++i) {
    const PlantNode& node = graph_.node(i);
    if (node.label.empty() || node.label[0] != 'E') continue;
    const MtgPlacement p = summary_.placement[i];
    if (p != MtgPlacement::kMeasured && p != MtgPlacement::kInterpolated) {
      continue;
    }
    const int index = std::stoi(node.label.substr(1));
    sum[index].first += graph_.InternodeLength(i) * 1000.0;
    ++sum[index].second;
  }
  for (const auto& [index, mm] : reference) {
    ASSERT_GT(sum[index].second, 10) << index;
    const double mean = sum[index].first / sum[index].second;
    EXPECT_NEAR(mean, mm, 1.5) << "E index " << index;
  }
}

TEST_F(AgrafTest, OptionsSelectClassesAndKeepUnplacedAxes) {
  PlantFromMtgOptions options;
  options.classes = {"E"};
  PlantGraph g;
  PlantFromMtgSummary s;
  ASSERT_TRUE(PlantGraphFromMtg(doc_, options, &g, &s).ok());
  EXPECT_EQ(s.unplaced_reasons["class not selected"], 23);
  EXPECT_EQ(g.size(), graph_.size());  // the flowers were unplaced anyway

  options = PlantFromMtgOptions();
  options.keep_unplaced_axes = true;
  ASSERT_TRUE(PlantGraphFromMtg(doc_, options, &g, &s).ok());
  EXPECT_EQ(s.unplaced, 0);
  EXPECT_EQ(g.size(), 1 + 2994);
  EXPECT_GT(s.collapsed, 0);
  EXPECT_LE(s.collapsed, summary_.unplaced);
  std::string why;
  EXPECT_TRUE(g.IsValid(&why)) << why;

  options = PlantFromMtgOptions();
  options.length_unit = "cm";
  ASSERT_TRUE(PlantGraphFromMtg(doc_, options, &g, &s).ok());
  EXPECT_NEAR(g.TotalLength(), 10.0 * graph_.TotalLength(), 1e-9);
  EXPECT_EQ(s.length_unit_source, "option");

  options = PlantFromMtgOptions();
  options.length_unit = "inch";
  const Status status = PlantGraphFromMtg(doc_, options, &g, &s);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("length_unit"), std::string::npos);
}

TEST_F(AgrafTest, RoundTripThroughTheWriter) {
  const std::string path = testing::TempDir("mtg_agraf_roundtrip") + "/a.mtg";
  ASSERT_TRUE(WriteMtg(path, graph_).ok());
  PlantGraph back;
  PlantFromMtgSummary s;
  const Status status =
      ReadPlantGraphFromMtgFile(path, PlantFromMtgOptions(), &back, &s);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(back.size(), graph_.size());
  // Only the measured positions are written as XX YY ZZ; the others are
  // placed again by PlantFrame's rule and come back where they were (below).
  // The writer may put subtrees in another order: nodes are matched by a
  // walk of both trees (as ExpectSameTree does), not by index.
  int measured = 0;
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (i > 0) {
      measured += graph_.node(i).position_source == PositionSource::kMeasured;
      EXPECT_EQ(back.node(j).position_source, graph_.node(i).position_source)
          << i;
    }
    const std::vector<int> ca = graph_.Children(i);
    const std::vector<int> cb = back.Children(j);
    ASSERT_EQ(ca.size(), cb.size()) << i;
    for (size_t k = 0; k < ca.size(); ++k) stack.push_back({ca[k], cb[k]});
  }
  EXPECT_LT(measured, graph_.size() / 2);
  EXPECT_EQ(s.with_coordinates, measured);
  EXPECT_EQ(s.length_unit, "mm");
  EXPECT_EQ(s.diameter_feature, "Diameter");
  ExpectSameTree(graph_, back, "agraf");
  EXPECT_NEAR(back.TotalLength(), graph_.TotalLength(), 1e-5);
}

// ---------------------------------------------------------------- small

TEST(PlantFromMtgTest, AxisIndexesSplitLikeAmapmod) {
  // AMAPmod manual: U3<U8<U14<U15 with U3 and U15 digitized (distance d):
  // len(U8) = 5d/12, len(U14) = 6d/12, len(U15) = d/12.
  const std::string text =
      Header("P\t1\tFREE\tFREE\tEXPLICIT\nU\t2\tFREE\tFREE\tEXPLICIT\n",
             "XX\tREAL\nYY\tREAL\nZZ\tREAL\n") +
      "ENTITY-CODE\t\tXX\tYY\tZZ\n"
      "/P1\t\t0\t0\t0\n"
      "^/U3\t\t0\t0\t10\n"
      "^<U8\n"
      "^<U14\n"
      "^<U15\t\t0\t0\t130\n";
  MtgDocument doc;
  ASSERT_TRUE(ParseMtg(text, "idx.mtg", &doc).ok());
  PlantGraph g;
  PlantFromMtgSummary s;
  PlantFromMtgOptions by_index;
  by_index.interpolation = MtgInterpolation::kAxisIndexes;
  ASSERT_TRUE(PlantGraphFromMtg(doc, by_index, &g, &s).ok());
  ASSERT_EQ(g.size(), 5);
  const double d = 0.120;  // m
  EXPECT_NEAR(g.InternodeLength(1), 0.010, 1e-12);
  EXPECT_NEAR(g.InternodeLength(2), 5 * d / 12, 1e-12);
  EXPECT_NEAR(g.InternodeLength(3), 6 * d / 12, 1e-12);
  EXPECT_NEAR(g.InternodeLength(4), d / 12, 1e-12);
  EXPECT_EQ(s.interpolated, 2);
  EXPECT_EQ(s.with_coordinates, 2);
  EXPECT_EQ(s.axes, 1);

  // PlantFrame's rule (OpenAlea compute_missing_points), the default: even
  // steps per vertex.
  ASSERT_TRUE(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s).ok());
  EXPECT_NEAR(g.InternodeLength(2), d / 3, 1e-12);
  EXPECT_NEAR(g.InternodeLength(4), d / 3, 1e-12);
}

TEST(PlantFromMtgTest, UnitFromCommentRootFromOriginAndInferredFather) {
  // No complex has coordinates: the root is the origin. "^<U2" then "^/E1":
  // the file leaves E1's father implicit; it is the last E of U1.
  const std::string text =
      "# units: cm\n" +
      Header(
          "P\t1\tFREE\tFREE\tEXPLICIT\nU\t2\tFREE\tFREE\tEXPLICIT\n"
          "E\t3\tFREE\tFREE\tEXPLICIT\n",
          "XX\tREAL\nYY\tREAL\nZZ\tREAL\nDiameter\tREAL\n") +
      "ENTITY-CODE\t\tXX\tYY\tZZ\tDiameter\n"
      "/P1\n"
      "^/U1\n"
      "\t/E1\t0\t0\t10\t2\n"
      "\t^<E2\t0\t0\t20\t\n"
      "^<U2\n"  // continues U1: U2 follows U1, no edge at scale 3
      "\t/E1\t0\t10\t20\t1\n";
  MtgDocument doc;
  ASSERT_TRUE(ParseMtg(text, "cm.mtg", &doc).ok());
  PlantGraph g;
  PlantFromMtgSummary s;
  ASSERT_TRUE(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s).ok());
  EXPECT_EQ(s.length_unit, "cm");
  EXPECT_EQ(s.length_unit_source, "comment line 1");
  EXPECT_EQ(s.diameter_unit, "cm");  // REAL diameter: the length unit
  EXPECT_NE(s.root_origin.find("origin"), std::string::npos);
  ASSERT_EQ(g.size(), 4);
  EXPECT_EQ(s.parents_inferred, 1);
  EXPECT_EQ(g.node(3).parent, 2);
  EXPECT_EQ(g.node(3).edge, EdgeType::kSuccessor);
  EXPECT_EQ(s.axes, 1);
  EXPECT_NEAR(g.node(3).position.y(), 0.10, 1e-12);
  EXPECT_NEAR(g.node(1).radius, 0.01, 1e-12);  // 2 cm diameter
  // E2 has no diameter: interpolated between 2 and 1 cm.
  EXPECT_NEAR(g.node(2).radius, 0.0075, 1e-12);
  EXPECT_NEAR(g.node(0).radius, 0.01, 1e-12);  // the first node's
}

TEST(PlantFromMtgTest, DiameterUnitFromCommentAndIntTenths) {
  const std::string body =
      Header("P\t1\tFREE\tFREE\tEXPLICIT\nE\t2\tFREE\tFREE\tEXPLICIT\n",
             "XX\tREAL\nYY\tREAL\nZZ\tREAL\nTopDia\tINT\n") +
      "ENTITY-CODE\t\tXX\tYY\tZZ\tTopDia\n"
      "/P1\n^/E1\t\t0\t0\t10\t40\n";
  MtgDocument doc;
  PlantGraph g;
  PlantFromMtgSummary s;
  // No comment: mm (default) and an INT TopDia in tenths of mm (agraf.drf).
  ASSERT_TRUE(ParseMtg(body, "d.mtg", &doc).ok());
  ASSERT_TRUE(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s).ok());
  EXPECT_EQ(s.length_unit, "mm");
  EXPECT_EQ(s.diameter_unit, "0.1mm");
  EXPECT_NEAR(g.node(1).radius, 0.002, 1e-12);
  EXPECT_NEAR(g.node(1).position.z(), 0.010, 1e-12);
  // Comments name both units; an unrelated "community: m" is not a unit.
  ASSERT_TRUE(ParseMtg("# community: m\n# length unit = cm\n"
                       "# Diameter_Unit: mm\n" +
                           body,
                       "d.mtg", &doc)
                  .ok());
  ASSERT_TRUE(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s).ok());
  EXPECT_EQ(s.length_unit, "cm");
  EXPECT_EQ(s.length_unit_source, "comment line 2");
  EXPECT_EQ(s.diameter_unit, "mm");
  EXPECT_NEAR(g.node(1).radius, 0.020, 1e-12);
  EXPECT_NEAR(g.node(1).position.z(), 0.10, 1e-12);
  // The file's declaration wins over options, and the summary says so.
  PlantFromMtgOptions options;
  options.length_unit = "m";
  options.diameter_unit = "cm";
  ASSERT_TRUE(PlantGraphFromMtg(doc, options, &g, &s).ok());
  EXPECT_NEAR(g.node(1).position.z(), 0.10, 1e-12);
  EXPECT_NEAR(g.node(1).radius, 0.020, 1e-12);
  EXPECT_NE(s.unit_option_overridden.find("declares cm"), std::string::npos)
      << s.unit_option_overridden;
  // Options are used where the file says nothing.
  ASSERT_TRUE(ParseMtg(body, "d.mtg", &doc).ok());
  ASSERT_TRUE(PlantGraphFromMtg(doc, options, &g, &s).ok());
  EXPECT_NEAR(g.node(1).position.z(), 10.0, 1e-12);
  EXPECT_NEAR(g.node(1).radius, 0.20, 1e-12);
  EXPECT_FALSE(s.length_unit_assumed);
}

TEST(PlantFromMtgTest, BranchTypeFeatureAndBadCoordinates) {
  const std::string head =
      Header("P\t1\tFREE\tFREE\tEXPLICIT\nE\t2\tFREE\tFREE\tEXPLICIT\n",
             "XX\tSTRING\nYY\tREAL\nZZ\tREAL\nBranchType\tSTRING\n") +
      "ENTITY-CODE\t\tXX\tYY\tZZ\tBranchType\n";
  MtgDocument doc;
  ASSERT_TRUE(ParseMtg(head + "/P1\n^/E1\t\t0\t0\t1\n"
                              "\t+E1\t1\t0\t1\tshoot\n",
                       "bt.mtg", &doc)
                  .ok());
  PlantGraph g;
  PlantFromMtgSummary s;
  ASSERT_TRUE(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s).ok());
  ASSERT_EQ(g.size(), 3);
  EXPECT_EQ(g.node(2).branch_type, BranchType::kShoot);
  EXPECT_EQ(g.node(1).branch_type, BranchType::kTrunk);

  ASSERT_TRUE(ParseMtg(head + "/P1\n^/E1\t\t0\t0\t1\n^<E2\t\tten\t0\t2\n",
                       "bt.mtg", &doc)
                  .ok());
  const Status status = PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, &s);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message().rfind("bt.mtg:19: ", 0), 0u) << status.message();
}

TEST(PlantFromMtgTest, RoundTripOfAHandMadePlant) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0.1, -0.2, 0.0), 0.02);
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0.1, -0.2, 0.3}, 0.015);
  const int b = g.AddNode(a, EdgeType::kSuccessor, {0.11, -0.2, 0.55}, 0.01);
  const int c = g.AddNode(a, EdgeType::kBranch, {0.3, -0.2, 0.4}, 0.005,
                          BranchType::kMainBranch);
  g.AddNode(c, EdgeType::kSuccessor, {0.45, -0.21, 0.42}, 0.004,
            BranchType::kMainBranch);
  g.AddNode(c, EdgeType::kBranch, {0.31, 0.0, 0.5}, 0.002,
            BranchType::kLeafClusterBranch);
  g.AddNode(b, EdgeType::kSuccessor, {0.12345678, -0.2, 0.7}, 0.008);
  g.AddNode(0, EdgeType::kBranch, {0.0, -0.25, 0.05}, 0.003,
            BranchType::kShoot);  // a basal shoot borne by the root
  g.mutable_node(b).features["NFe"] = "4";
  for (const std::string unit : {"mm", "cm", "m"}) {
    MtgWriteOptions options;
    options.length_unit = unit;
    options.precision = unit == "m" ? 9 : 7;
    const std::string path =
        testing::TempDir("mtg_hand_roundtrip_" + unit) + "/hand.mtg";
    ASSERT_TRUE(WriteMtg(path, g, options).ok());
    PlantGraph back;
    PlantFromMtgSummary s;
    const Status status =
        ReadPlantGraphFromMtgFile(path, PlantFromMtgOptions(), &back, &s);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_EQ(s.length_unit, unit);
    ASSERT_EQ(back.size(), g.size()) << unit;
    ExpectSameTree(g, back, unit);
    EXPECT_EQ(s.axes, 4);
  }
}

}  // namespace
}  // namespace plantkit
