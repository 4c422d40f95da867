#include "plantkit/modeling/skeleton_edit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Trunk 0-1-2-3 up Z (0.5 m internodes); a main branch on node 1 (4-5, +X),
// with a lateral on node 4 (6, +Y); a second main branch on node 2 (7, -X).
PlantGraph Tree() {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.05);
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.5}, 0.0);
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 1.0}, 0.0);
  g.AddNode(2, EdgeType::kSuccessor, {0, 0, 1.5}, 0.0);
  g.AddNode(1, EdgeType::kBranch, {0.3, 0, 0.7}, 0.0, BranchType::kMainBranch);
  g.AddNode(4, EdgeType::kSuccessor, {0.6, 0, 0.9}, 0.0,
            BranchType::kMainBranch);
  g.AddNode(4, EdgeType::kBranch, {0.3, 0.2, 0.8}, 0.0,
            BranchType::kLateralBranch);
  g.AddNode(2, EdgeType::kBranch, {-0.4, 0, 1.2}, 0.0, BranchType::kMainBranch);
  return g;
}

SkeletonEdit Op(SkeletonEditOp op, int node) {
  SkeletonEdit e;
  e.op = op;
  e.node = node;
  return e;
}

void ExpectValid(const PlantGraph& g) {
  std::string why;
  EXPECT_TRUE(g.IsValid(&why)) << why;
}

TEST(SkeletonEditTest, MoveNodeOnlyThatNode) {
  PlantGraph g = Tree();
  SkeletonEdit e = Op(SkeletonEditOp::kMoveNode, 5);
  e.vector = {0, 0, 0.1};
  ASSERT_TRUE(ApplySkeletonEdit(e, &g).ok());
  EXPECT_TRUE(
      g.node(NodeId(5)).position.isApprox(Eigen::Vector3d(0.6, 0, 1.0)));
  EXPECT_TRUE(
      g.node(NodeId(4)).position.isApprox(Eigen::Vector3d(0.3, 0, 0.7)));
  e.absolute = true;
  e.vector = {1, 1, 1};
  ASSERT_TRUE(ApplySkeletonEdit(e, &g).ok());
  EXPECT_EQ(g.node(NodeId(5)).position, Eigen::Vector3d(1, 1, 1));
  ExpectValid(g);
}

TEST(SkeletonEditTest, LineModeMovesCopiesDeletesTheAxisAlone) {
  PlantGraph g = Tree();
  SkeletonEdit move =
      Op(SkeletonEditOp::kMoveBranch, 5);  // any node of the axis
  move.vector = {0, 0, 0.05};
  ASSERT_TRUE(ApplySkeletonEdit(move, &g).ok());
  EXPECT_NEAR(g.node(NodeId(4)).position.z(), 0.75, 1e-12);
  EXPECT_NEAR(g.node(NodeId(5)).position.z(), 0.95, 1e-12);
  EXPECT_NEAR(g.node(NodeId(6)).position.z(), 0.8, 1e-12);  // the lateral stays
  SkeletonEdit copy = Op(SkeletonEditOp::kCopyBranch, 4);
  copy.bearer = 3;
  SkeletonEditSummary sum;
  ASSERT_TRUE(ApplySkeletonEdit(copy, &g, &sum).ok());
  EXPECT_EQ(sum.nodes_added, 2);  // the axis without its lateral
  EXPECT_EQ(g.size(), 10);
  ExpectValid(g);
  // The copy sits on node 3 as the original sat on node 1.
  const auto axes = g.Axes();
  bool found = false;
  for (const Axis& a : axes) {
    if (a.base_node == g.index_of(NodeId(3))) {
      found = true;
      EXPECT_TRUE(g.node(a.nodes[0])
                      .position.isApprox(Eigen::Vector3d(0.3, 0, 1.5 + 0.25)));
      EXPECT_EQ(a.nodes.size(), 2u);
    }
  }
  EXPECT_TRUE(found);
  // Deleting an axis that bears a lateral is refused in line mode.
  const Status bears =
      ApplySkeletonEdit(Op(SkeletonEditOp::kDeleteBranch, 4), &g);
  EXPECT_EQ(bears.code(), StatusCode::kInvalidInput);
  EXPECT_NE(bears.message().find("delete_group"), std::string::npos);
  ASSERT_TRUE(ApplySkeletonEdit(Op(SkeletonEditOp::kDeleteBranch, 7), &g).ok());
  EXPECT_FALSE(g.contains(NodeId(7)));
  ExpectValid(g);
}

TEST(SkeletonEditTest, GroupModeMovesRotatesScalesTheWholeSubtree) {
  PlantGraph g = Tree();
  SkeletonEdit move = Op(SkeletonEditOp::kMoveGroup, 5);
  move.vector = {0, 0.1, 0};
  ASSERT_TRUE(ApplySkeletonEdit(move, &g).ok());
  EXPECT_NEAR(g.node(NodeId(6)).position.y(), 0.3,
              1e-12);  // the lateral moved too
  EXPECT_NEAR(g.node(NodeId(4)).position.y(), 0.1, 1e-12);
  g = Tree();
  SkeletonEdit rot = Op(SkeletonEditOp::kRotateGroup, 4);
  rot.angle_deg = 90;  // about the trunk's tangent at node 1 (Z)
  ASSERT_TRUE(ApplySkeletonEdit(rot, &g).ok());
  EXPECT_TRUE(
      g.node(NodeId(4)).position.isApprox(Eigen::Vector3d(0, 0.3, 0.7), 1e-12));
  EXPECT_TRUE(g.node(NodeId(6)).position.isApprox(
      Eigen::Vector3d(-0.2, 0.3, 0.8), 1e-12));
  EXPECT_TRUE(g.node(NodeId(7)).position.isApprox(
      Eigen::Vector3d(-0.4, 0, 1.2)));  // untouched
  g = Tree();
  SkeletonEdit scale =
      Op(SkeletonEditOp::kScaleGroup, 6);  // the lateral's own group
  scale.factor = 2;
  ASSERT_TRUE(ApplySkeletonEdit(scale, &g).ok());
  EXPECT_TRUE(g.node(NodeId(6)).position.isApprox(
      Eigen::Vector3d(0.3, 0.4, 0.9), 1e-12));
  scale.factor = 0;
  EXPECT_EQ(ApplySkeletonEdit(scale, &g).code(), StatusCode::kInvalidInput);
  SkeletonEdit copy = Op(SkeletonEditOp::kCopyGroup, 4);
  copy.angle_deg = 180;
  SkeletonEditSummary sum;
  ASSERT_TRUE(ApplySkeletonEdit(copy, &g, &sum).ok());
  EXPECT_EQ(sum.nodes_added, 3);  // axis + lateral
  ExpectValid(g);
  const int before = g.size();
  ASSERT_TRUE(ApplySkeletonEdit(Op(SkeletonEditOp::kDeleteGroup, 5), &g).ok());
  EXPECT_EQ(g.size(), before - 3);
  ExpectValid(g);
}

TEST(SkeletonEditTest, ImpossibleEditsAreRefusedAndChangeNothing) {
  PlantGraph g = Tree();
  const PlantGraph before = g;
  EXPECT_NE(ApplySkeletonEdit(Op(SkeletonEditOp::kDeleteGroup, 2), &g)
                .message()
                .find("trunk"),
            std::string::npos);
  EXPECT_NE(ApplySkeletonEdit(Op(SkeletonEditOp::kMoveGroup, 99), &g)
                .message()
                .find("node 99"),
            std::string::npos);
  SkeletonEdit prop;
  prop.op = SkeletonEditOp::kSetProperty;
  prop.branch_type = BranchType::kMainBranch;
  prop.property = "colour";
  prop.value = "green";
  EXPECT_FALSE(ApplySkeletonEdit(prop, &g).ok());
  std::string diff;
  EXPECT_TRUE(g.SameAs(before, &diff)) << diff;
}

TEST(SkeletonEditTest, BatchPropertiesByType) {
  PlantGraph g = Tree();
  SkeletonEdit t;
  t.op = SkeletonEditOp::kSetType;
  t.branch_type = BranchType::kMainBranch;
  t.new_type = BranchType::kShoot;
  SkeletonEditSummary sum;
  ASSERT_TRUE(ApplySkeletonEdit(t, &g, &sum).ok());
  EXPECT_EQ(sum.branches_changed, 2);
  for (int i = 0; i < g.size(); ++i)
    EXPECT_NE(g.node(i).branch_type, BranchType::kMainBranch);
  SkeletonEdit p;
  p.op = SkeletonEditOp::kSetProperty;
  p.branch_type = BranchType::kShoot;
  p.property = "organs";
  p.value = "leaf,flower";
  ASSERT_TRUE(ApplySkeletonEdit(p, &g).ok());
  p.property = "radius";
  p.value = "0.004";
  ASSERT_TRUE(ApplySkeletonEdit(p, &g).ok());
  EXPECT_EQ(g.node(NodeId(5)).features.at("organs"), "leaf,flower");
  EXPECT_DOUBLE_EQ(g.node(NodeId(5)).radius, 0.004);
  EXPECT_DOUBLE_EQ(g.node(NodeId(6)).radius, 0.0);  // lateral: not a shoot
  // A radius given by the user is kept like a measurement.
  EXPECT_EQ(g.node(NodeId(5)).radius_source, ValueSource::kMeasured);
  for (const char* bad : {"", "leaf,", ",leaf", "leaf fruit", "leaf;bud"}) {
    p.property = "organs";
    p.value = bad;
    const Status s = ApplySkeletonEdit(p, &g);
    EXPECT_FALSE(s.ok()) << "'" << bad << "'";
    EXPECT_NE(s.message().find("organ types"), std::string::npos)
        << s.message();
  }
  EXPECT_EQ(g.node(NodeId(5)).features.at("organs"), "leaf,flower");
}

TEST(SkeletonEditTest, ClusterBranchesAlongABranch) {
  PlantGraph g = Tree();
  SkeletonEdit c =
      Op(SkeletonEditOp::kAddClusterBranches, 2);  // along the trunk
  c.count = 5;
  c.length = 0.05;
  c.angle_deg = 60;
  c.divergence_deg = 137.5;
  c.from = 0.2;
  c.to = 1.0;
  SkeletonEditSummary sum;
  ASSERT_TRUE(ApplySkeletonEdit(c, &g, &sum).ok());
  ExpectValid(g);
  const auto axes = g.Axes();
  std::vector<Eigen::Vector3d> dirs;
  for (const Axis& a : axes) {
    if (a.branch_type != BranchType::kLeafClusterBranch) continue;
    const Eigen::Vector3d base = g.node(a.base_node).position;
    const Eigen::Vector3d d = g.node(a.nodes[0]).position - base;
    EXPECT_NEAR(d.norm(), 0.05, 1e-12);
    EXPECT_NEAR(std::acos(d.normalized().z()) * 180 / kPi, 60,
                1e-9);                // to the trunk (Z)
    EXPECT_NEAR(base.x(), 0, 1e-12);  // on the trunk's axis
    dirs.push_back(Eigen::Vector3d(d.x(), d.y(), 0).normalized());
  }
  ASSERT_EQ(dirs.size(), 5u);
  for (size_t i = 1; i < dirs.size(); ++i) {
    const double turn =
        std::atan2(dirs[i - 1].cross(dirs[i]).z(), dirs[i - 1].dot(dirs[i]));
    EXPECT_NEAR(std::remainder(turn * 180 / kPi - 137.5, 360), 0, 1e-9);
  }
}

TEST(SkeletonEditTest, ScriptReplayWithoutLastStepIsTheStateBefore) {
  const std::string script = R"({"steps": [
      {"op": "rotate_group", "node": 4, "angle_deg": 45},
      {"op": "copy_group", "node": 7, "bearer": 3, "angle_deg": 90},
      {"op": "add_cluster_branches", "node": 5, "count": 3, "length": 0.03, "angle_deg": 50},
      {"op": "move_node", "node": 3, "by": [0, 0, 0.2]},
      {"op": "delete_group", "node": 6}]})";
  std::vector<SkeletonEdit> steps;
  ASSERT_TRUE(ParseSkeletonEditScript(script, "s.json", &steps).ok());
  ASSERT_EQ(steps.size(), 5u);
  for (size_t k = 1; k <= steps.size(); ++k) {
    PlantGraph step_by_step = Tree();
    for (size_t i = 0; i + 1 < k; ++i)
      ASSERT_TRUE(ApplySkeletonEdit(steps[i], &step_by_step).ok());
    PlantGraph replay = Tree();
    ASSERT_TRUE(ApplySkeletonEditScript(steps, static_cast<int>(k) - 1,
                                        "s.json", &replay)
                    .ok());
    std::string diff;
    EXPECT_TRUE(replay.SameAs(step_by_step, &diff))
        << "k " << k << ": " << diff;
    ExpectValid(replay);
  }
  PlantGraph g = Tree();
  std::vector<SkeletonEdit> bad;
  ASSERT_TRUE(ParseSkeletonEditScript(
                  R"({"steps": [{"op": "move_node", "node": 1, "by": [0, 0, 1]},
                                {"op": "delete_group", "node": 0}]})",
                  "b.json", &bad)
                  .ok());
  const PlantGraph before = g;
  const Status st = ApplySkeletonEditScript(bad, -1, "b.json", &g);
  EXPECT_NE(st.message().find("steps[1] (delete_group)"), std::string::npos)
      << st.message();
  std::string diff;
  EXPECT_TRUE(g.SameAs(before, &diff)) << diff;  // all or nothing
  EXPECT_NE(
      ParseSkeletonEditScript(
          R"({"steps": [{"op": "scale_group", "node": 1, "factor": -1}]})",
          "f.json", &bad)
          .message()
          .find("steps[0].factor"),
      std::string::npos);
  EXPECT_NE(ParseSkeletonEditScript(
                R"({"steps": [{"op": "explode", "node": 1}]})", "f.json", &bad)
                .message()
                .find("steps[0].op"),
            std::string::npos);
}

}  // namespace
}  // namespace plantkit
