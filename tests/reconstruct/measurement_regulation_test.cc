#include "plantkit/reconstruct/measurement_regulation.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/test_util.h"

namespace plantkit {
namespace {

Eigen::Vector3d Cm(double x, double y, double z) {
  return Eigen::Vector3d(x, y, z) * 0.01;
}

double PolylineLength(const std::vector<Eigen::Vector3d>& pts) {
  double total = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) total += (pts[i] - pts[i - 1]).norm();
  return total;
}

// The coordinates of tests/data/digitizer/young_apple.txt, typed again here so
// the expectations do not come from the code under test.
const std::vector<Eigen::Vector3d> kTrunk = {
    Cm(0.0, 0.0, 0.0),   Cm(0.5, 0.3, 16.0),  Cm(1.0, 0.2, 33.0),
    Cm(1.2, -0.4, 50.0), Cm(1.5, -0.2, 68.0), Cm(1.6, 0.3, 85.0),
    Cm(1.8, 0.5, 101.0), Cm(1.9, 0.4, 114.0)};
const std::vector<Eigen::Vector3d> kBranch1 = {
    Cm(10.0, -1.0, 55.0), Cm(19.0, -1.5, 60.0), Cm(28.0, -2.0, 63.0),
    Cm(36.0, -2.2, 64.0)};
const std::vector<Eigen::Vector3d> kBranch2 = {
    Cm(-6.0, 5.0, 80.0), Cm(-13.0, 9.5, 83.0), Cm(-19.0, 13.0, 84.5)};
const std::vector<Eigen::Vector3d> kBranch3 = {Cm(2.0, -8.0, 90.0),
                                               Cm(2.5, -15.0, 93.0)};
const std::vector<Eigen::Vector3d> kLateral = {Cm(21.0, 5.0, 66.0),
                                               Cm(23.0, 10.0, 70.0)};

// Foot of the perpendicular from p on segment a-b.
Eigen::Vector3d Foot(const Eigen::Vector3d& p,
                     const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b) {
  const double t = (p - a).dot(b - a) / (b - a).squaredNorm();
  return a + t * (b - a);
}

TEST(MeasurementRegulation, YoungAppleFixture) {
  PlantGraph g;
  Status s = ReadPlantGraphFromDigitizerFile(
      testing::DataPath("digitizer/young_apple.txt"),
      MeasurementRegulationOptions(), &g);
  ASSERT_TRUE(s.ok()) << s.ToString();
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  // 8 trunk nodes + 1 split node (branch 2) + 4 + 3 + 2 + 2.
  EXPECT_EQ(g.size(), 20);
  const std::vector<Axis> axes = g.Axes();
  ASSERT_EQ(axes.size(), 5u);
  EXPECT_EQ(axes[0].nodes.size(), 9u);
  EXPECT_EQ(axes[1].nodes.size(), 4u);
  EXPECT_EQ(axes[2].nodes.size(), 3u);
  EXPECT_EQ(axes[3].nodes.size(), 2u);
  EXPECT_EQ(axes[4].nodes.size(), 2u);
  EXPECT_EQ(axes[0].branch_type, BranchType::kTrunk);
  EXPECT_EQ(axes[1].branch_type, BranchType::kMainBranch);
  EXPECT_EQ(axes[2].branch_type, BranchType::kMainBranch);
  EXPECT_EQ(axes[3].branch_type, BranchType::kMainBranch);
  EXPECT_EQ(axes[4].branch_type, BranchType::kLateralBranch);
  EXPECT_EQ(axes[4].order, 2);
  EXPECT_EQ(axes[4].parent_axis, 1);
  EXPECT_EQ(g.MaxBranchOrder(), 2);

  // Bearing nodes: trunk node at 50 cm, the split node, trunk node at 85 cm,
  // second node of branch 1.
  EXPECT_LE((g.node(axes[1].base_node).position - kTrunk[3]).norm(), 1e-12);
  EXPECT_LE((g.node(axes[3].base_node).position - kTrunk[5]).norm(), 1e-12);
  EXPECT_LE((g.node(axes[4].base_node).position - kBranch1[1]).norm(), 1e-12);
  const Eigen::Vector3d foot = Foot(Cm(2.6, 0.0, 76.5), kTrunk[4], kTrunk[5]);
  const PlantNode& split = g.node(axes[2].base_node);
  EXPECT_LE((split.position - foot).norm(), 1e-12);
  EXPECT_EQ(split.features.at("digitizer_split"), "1");
  // The split node sits between the trunk nodes at 68 and 85 cm.
  EXPECT_LE((g.node(split.parent).position - kTrunk[4]).norm(), 1e-12);
  EXPECT_LE(
      (g.node(g.Successor(axes[2].base_node)).position - kTrunk[5]).norm(),
      1e-12);

  // Total length, from the coordinates.
  const double expected =
      PolylineLength(kTrunk) + (kBranch1[0] - kTrunk[3]).norm() +
      PolylineLength(kBranch1) + (kBranch2[0] - foot).norm() +
      PolylineLength(kBranch2) + (kBranch3[0] - kTrunk[5]).norm() +
      PolylineLength(kBranch3) + (kLateral[0] - kBranch1[1]).norm() +
      PolylineLength(kLateral);
  EXPECT_NEAR(g.TotalLength(), expected, 1e-12);
  // The trunk top is the last trunk point and carries its line number.
  const PlantNode& top = g.node(axes[0].nodes.back());
  EXPECT_LE((top.position - kTrunk.back()).norm(), 1e-12);
  EXPECT_EQ(top.features.at("digitizer_line"), "14");
}

TEST(MeasurementRegulation, PressByPressOutcomes) {
  MeasurementRegulation reg;
  PressOutcome o;
  ASSERT_TRUE(reg.AddPoint(Cm(0, 0, 0), 1, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kFirstPoint);
  EXPECT_EQ(reg.state(), MeasurementRegulation::State::kOnBranch);
  ASSERT_TRUE(reg.AddPoint(Cm(0, 0, 20), 2, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kNode);
  EXPECT_EQ(o.axis, 0);
  EXPECT_EQ(o.node, 1);
  EXPECT_EQ(o.node_in_axis, 1);
  EXPECT_NEAR(o.distance, 0.20, 1e-12);
  ASSERT_TRUE(reg.AddPoint(Cm(0, 0, 40), 3, &o).ok());
  // 3 mm from the tip: end of the branch.
  ASSERT_TRUE(reg.AddPoint(Cm(0, 0.3, 40), 4, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kEndOfBranch);
  EXPECT_EQ(o.node, 2);
  EXPECT_EQ(reg.state(), MeasurementRegulation::State::kExpectInsertion);
  ASSERT_TRUE(reg.AddPoint(Cm(0.2, 0, 40), 5, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kRepeatedTip);
  EXPECT_EQ(reg.graph().size(), 3);
  // 2 cm beside the trunk, 30 cm up: splits the internode 20-40 cm.
  ASSERT_TRUE(reg.AddPoint(Cm(2, 0, 30), 6, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kInsertion);
  EXPECT_EQ(o.axis, 1);
  EXPECT_EQ(o.bearing_axis, 0);
  EXPECT_TRUE(o.splits_internode);
  EXPECT_EQ(o.split_from, 1);
  EXPECT_EQ(o.split_to, 2);
  EXPECT_NEAR(o.distance, 0.02, 1e-12);
  EXPECT_EQ(reg.graph().size(), 3);  // the split waits for the first node
  ASSERT_TRUE(reg.AddPoint(Cm(10, 0, 35), 7, &o).ok());
  EXPECT_EQ(o.kind, PressKind::kNode);
  EXPECT_EQ(o.split_node, 2);  // the trunk tip moved to index 3
  EXPECT_EQ(o.node, 4);
  EXPECT_NEAR(o.distance, (Cm(10, 0, 35) - Cm(0, 0, 30)).norm(), 1e-12);
  EXPECT_EQ(reg.graph().size(), 5);
  EXPECT_EQ(reg.graph().node(4).parent, 2);
  EXPECT_EQ(reg.graph().node(4).edge, EdgeType::kBranch);
  EXPECT_EQ(reg.graph().node(3).parent, 2);

  // Undo the branch's first node: the split goes with it.
  ASSERT_TRUE(reg.Undo().ok());
  EXPECT_EQ(reg.graph().size(), 3);
  EXPECT_EQ(reg.num_presses(), 6);
  EXPECT_EQ(reg.state(), MeasurementRegulation::State::kOnBranch);
  // Undo the insertion: back to expecting one.
  ASSERT_TRUE(reg.Undo().ok());
  EXPECT_EQ(reg.state(), MeasurementRegulation::State::kExpectInsertion);
  // Now insert 0.5 cm above the trunk node at 20 cm: attached to that node.
  ASSERT_TRUE(reg.AddPoint(Cm(1, 0, 20.5), 8, &o).ok());
  EXPECT_FALSE(o.splits_internode);
  EXPECT_EQ(o.bearing_node, 1);
  ASSERT_TRUE(reg.AddPoint(Cm(8, 0, 25), 9, &o).ok());
  EXPECT_EQ(reg.graph().size(), 4);
  EXPECT_EQ(reg.graph().node(3).parent, 1);
}

TEST(MeasurementRegulation, InsertionFarFromEveryAxisNamesTheLine) {
  DigitizerRecording rec;
  ASSERT_TRUE(ParseDigitizerText("# units: cm\n0 0 0\n0 0 50\n0 0 50\n"
                                 "10 0 25\n15 0 30\n",
                                 "plant.txt", &rec)
                  .ok());
  PlantGraph g;
  Status s = PlantGraphFromDigitizer(rec, MeasurementRegulationOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message().rfind("plant.txt:5: insertion point is 10.00 cm from "
                              "the nearest digitized axis",
                              0),
            0u)
      << s.message();
}

TEST(MeasurementRegulation, BranchEndingAtItsInsertionIsRejected) {
  MeasurementRegulation reg;
  for (const Eigen::Vector3d& p :
       {Cm(0, 0, 0), Cm(0, 0, 30), Cm(0, 0, 30), Cm(1, 0, 15)}) {
    ASSERT_TRUE(reg.AddPoint(p, 0, nullptr).ok());
  }
  Status s = reg.AddPoint(Cm(1, 0.1, 15), 0, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("press 5"), std::string::npos) << s.message();
  EXPECT_EQ(reg.num_presses(), 4);  // not accepted
}

TEST(MeasurementRegulation, UndoReplaysExactly) {
  DigitizerRecording rec;
  ASSERT_TRUE(
      ReadDigitizerText(testing::DataPath("digitizer/young_apple.txt"), &rec)
          .ok());
  MeasurementRegulation reg;
  std::vector<int> sizes;
  for (const DigitizerPoint& p : rec.points) {
    ASSERT_TRUE(reg.AddPoint(p.position, p.line, nullptr).ok());
    sizes.push_back(reg.graph().size());
  }
  const PlantGraph full = reg.graph();
  for (int i = static_cast<int>(rec.points.size()) - 1; i > 0; --i) {
    ASSERT_TRUE(reg.Undo().ok());
    EXPECT_EQ(reg.graph().size(), sizes[i - 1]) << "after undoing press " << i;
  }
  ASSERT_TRUE(reg.Undo().ok());
  EXPECT_TRUE(reg.graph().empty());
  EXPECT_EQ(reg.Undo().code(), StatusCode::kInvalidInput);
  // Pressing everything again gives the same graph.
  for (const DigitizerPoint& p : rec.points)
    ASSERT_TRUE(reg.AddPoint(p.position, p.line, nullptr).ok());
  ASSERT_EQ(reg.graph().size(), full.size());
  for (int i = 0; i < full.size(); ++i) {
    EXPECT_EQ(reg.graph().node(i).parent, full.node(i).parent);
    EXPECT_EQ(reg.graph().node(i).position, full.node(i).position);
  }
}

TEST(MeasurementRegulation, InsertionOnTheFirstInternodeOfABranch) {
  // Trunk 0 -> 40 cm; a branch from the trunk node at 20 cm out to x = 30
  // cm; then a second-order branch inserted half-way along the branch's first
  // internode (x = 15 cm), which must split it.
  MeasurementRegulation reg;
  PressOutcome o;
  for (const Eigen::Vector3d& p :
       {Cm(0, 0, 0), Cm(0, 0, 20), Cm(0, 0, 40), Cm(0, 0, 40), Cm(0.5, 0, 20),
        Cm(30, 0, 20), Cm(40, 0, 22), Cm(40, 0, 22), Cm(15, 1, 20)}) {
    ASSERT_TRUE(reg.AddPoint(p, 0, &o).ok());
  }
  EXPECT_EQ(o.kind, PressKind::kInsertion);
  EXPECT_EQ(o.bearing_axis, 1);
  EXPECT_TRUE(o.splits_internode);
  EXPECT_EQ(o.split_from, 1);  // the trunk node at 20 cm bears the branch
  EXPECT_EQ(o.split_to, 3);    // the branch's first node
  ASSERT_TRUE(reg.AddPoint(Cm(15, 10, 25), 0, &o).ok());
  const PlantGraph& g = reg.graph();
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  ASSERT_EQ(g.size(), 7);
  const std::vector<Axis> axes = g.Axes();
  ASSERT_EQ(axes.size(), 3u);
  // The branch now starts with the split node at (15, 0, 20) cm.
  const int split = axes[1].nodes.front();
  EXPECT_LE((g.node(split).position - Cm(15, 0, 20)).norm(), 1e-12);
  EXPECT_EQ(g.node(split).edge, EdgeType::kBranch);
  EXPECT_EQ(g.node(split).parent, 1);
  EXPECT_EQ(axes[1].nodes.size(), 3u);
  EXPECT_EQ(axes[2].base_node, split);
  EXPECT_EQ(axes[2].order, 2);
  EXPECT_NEAR(g.TotalLength(),
              0.40 + 0.30 + (Cm(40, 0, 22) - Cm(30, 0, 20)).norm() +
                  (Cm(15, 10, 25) - Cm(15, 0, 20)).norm(),
              1e-12);
}

TEST(MeasurementRegulationOptions, IsValidNamesTheField) {
  MeasurementRegulationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.insertion_tolerance = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("insertion_tolerance = -1"), std::string::npos);
  o = MeasurementRegulationOptions();
  o.end_of_branch_tolerance = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("end_of_branch_tolerance"), std::string::npos);
  EXPECT_THROW(MeasurementRegulation reg(o), std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
