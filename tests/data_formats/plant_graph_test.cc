#include "plantkit/data_formats/plant_graph.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace plantkit {
namespace {

// Trunk of three internodes with one branch of two internodes on its second
// node.
PlantGraph SmallTree() {
  PlantGraph g;
  const int root = g.AddRoot({0, 0, 0}, 0.05);
  const int t1 = g.AddNode(root, EdgeType::kSuccessor, {0, 0, 1});
  const int t2 = g.AddNode(t1, EdgeType::kSuccessor, {0, 0, 2});
  g.AddNode(t2, EdgeType::kSuccessor, {0, 0, 3});
  const int b1 =
      g.AddNode(t1, EdgeType::kBranch, {1, 0, 1}, 0.0, BranchType::kMainBranch);
  g.AddNode(b1, EdgeType::kSuccessor, {2, 0, 1}, 0.0, BranchType::kMainBranch);
  return g;
}

TEST(PlantGraph, AxesOrdersAndRanks) {
  const PlantGraph g = SmallTree();
  const std::vector<Axis> axes = g.Axes();
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[0].nodes, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(axes[0].base_node, -1);
  EXPECT_EQ(axes[0].order, 0);
  EXPECT_EQ(axes[1].nodes, (std::vector<int>{4, 5}));
  EXPECT_EQ(axes[1].base_node, 1);
  EXPECT_EQ(axes[1].parent_axis, 0);
  EXPECT_EQ(axes[1].order, 1);
  EXPECT_EQ(axes[1].branch_type, BranchType::kMainBranch);
  EXPECT_EQ(g.MaxBranchOrder(), 1);
  EXPECT_EQ(g.RanksFromTop(), (std::vector<int>{4, 3, 2, 1, 2, 1}));
  EXPECT_EQ(g.AxisOfNodes(), (std::vector<int>{0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(g.Children(1), (std::vector<int>{2, 4}));
  EXPECT_EQ(g.Successor(3), -1);
}

TEST(PlantGraph, LengthsAreEuclidean) {
  const PlantGraph g = SmallTree();
  EXPECT_DOUBLE_EQ(g.InternodeLength(0), 0.0);
  EXPECT_DOUBLE_EQ(g.InternodeLength(4), 1.0);
  EXPECT_DOUBLE_EQ(g.TotalLength(), 5.0);
  std::string error;
  EXPECT_TRUE(g.IsValid(&error)) << error;
}

TEST(PlantGraph, RejectsSecondSuccessorAndBadParent) {
  PlantGraph g = SmallTree();
  EXPECT_THROW(g.AddNode(1, EdgeType::kSuccessor, {0, 0, 0}),
               std::invalid_argument);
  EXPECT_THROW(g.AddNode(99, EdgeType::kBranch, {0, 0, 0}),
               std::invalid_argument);
  EXPECT_THROW(g.AddRoot({0, 0, 0}), std::invalid_argument);
  try {
    g.AddNode(-1, EdgeType::kBranch, {0, 0, 0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ERROR (AddNode)"), std::string::npos)
        << e.what();
  }
}

TEST(PlantGraph, InvalidRadiusIsReported) {
  PlantGraph g = SmallTree();
  g.mutable_node(2).radius = -1.0;
  std::string error;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("node 2"), std::string::npos) << error;
}

}  // namespace
}  // namespace plantkit
