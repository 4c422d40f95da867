#include "plantkit/modeling/pipe_model_radii.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace plantkit {
namespace {

// A random tree (seeded): each new node continues an axis tip or branches off
// any node, with the branch type following the order.
PlantGraph RandomTree(int n, unsigned seed) {
  std::mt19937 rng(seed);
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  std::vector<int> order = {0};
  for (int i = 1; i < n; ++i) {
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(rng);
    const bool can_succeed = g.Successor(parent) < 0;
    const bool branch = !can_succeed || (rng() % 3 == 0);
    const int o = order[parent] + (branch ? 1 : 0);
    const Eigen::Vector3d p =
        g.node(parent).position +
        Eigen::Vector3d(0.01 * (rng() % 7), 0.01 * (rng() % 5), 0.05);
    g.AddNode(parent, branch ? EdgeType::kBranch : EdgeType::kSuccessor, p, 0.0,
              DefaultBranchTypeForOrder(o));
    order.push_back(o);
  }
  return g;
}

TEST(PipeModelRadiiTest, TwoTipsMeetInTheIdentity) {
  // Root -> a (successor) tip of 1 mm, and -> b (branch) tip of 2 mm.
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1}, 0.0, BranchType::kTrunk);
  g.AddNode(0, EdgeType::kBranch, {1, 0, 1}, 0.0, BranchType::kShoot);
  PipeModelOptions o;
  o.tip_radius[BranchType::kTrunk] = 0.001;
  o.tip_radius[BranchType::kShoot] = 0.002;
  const PipeModelSummary s = AssignPipeModelRadii(o, &g);
  EXPECT_DOUBLE_EQ(g.node(1).radius, 0.001);
  EXPECT_DOUBLE_EQ(g.node(2).radius, 0.002);
  EXPECT_DOUBLE_EQ(g.node(0).radius, std::sqrt(0.001 * 0.001 + 0.002 * 0.002));
  EXPECT_EQ(s.num_tips, 2);
  EXPECT_EQ(s.num_assigned, 3);
  EXPECT_DOUBLE_EQ(s.root_radius, g.node(0).radius);
}

TEST(PipeModelRadiiTest, InvariantsOnARandomTree) {
  PlantGraph g = RandomTree(2000, 7);
  const PipeModelOptions o =
      PipeModelOptions::FromSpecies(DefaultAppleSpecies());
  AssignPipeModelRadii(o, &g);
  int branchings = 0;
  for (int i = 0; i < g.size(); ++i) {
    const std::vector<int> children = g.Children(i);
    const double r = g.node(i).radius;
    EXPECT_GT(r, 0.0);
    double sum_sq = 0.0;
    for (int c : children) {
      // Non-increasing toward the tips.
      EXPECT_GE(r, g.node(c).radius) << i << " -> " << c;
      sum_sq += g.node(c).radius * g.node(c).radius;
    }
    if (children.empty()) {
      EXPECT_EQ(r, o.TipRadius(g.node(i).branch_type)) << i;
    } else if (children.size() == 1) {
      EXPECT_EQ(r, g.node(children[0]).radius) << i;  // constant along axis
    } else {
      ++branchings;
      EXPECT_NEAR(r * r, sum_sq, 1e-15 * sum_sq) << i;
    }
  }
  EXPECT_GT(branchings, 100);
}

TEST(PipeModelRadiiTest, TipRadiiFromTheSpecies) {
  const Species s = DefaultAppleSpecies();
  const PipeModelOptions o = PipeModelOptions::FromSpecies(s);
  for (const BranchTypeProperties& p : s.branch_types)
    EXPECT_EQ(o.TipRadius(p.type), p.tip_radius);
  EXPECT_EQ(o.TipRadius(static_cast<BranchType>(101)), o.default_tip_radius);
}

TEST(PipeModelRadiiTest, KeepsMeasuredRadii) {
  // Trunk 0-1-2 with a branch 3 on node 1; node 2 measured at 5 mm.
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 2}, 0.005);
  g.AddNode(1, EdgeType::kBranch, {1, 0, 2}, 0.0, BranchType::kShoot);
  PipeModelOptions o;
  o.default_tip_radius = 0.001;
  PlantGraph kept = g;
  const PipeModelSummary s = AssignPipeModelRadii(o, &kept);
  EXPECT_EQ(s.num_measured_kept, 1);
  EXPECT_EQ(kept.node(2).radius, 0.005);
  EXPECT_DOUBLE_EQ(kept.node(1).radius, std::sqrt(0.005 * 0.005 + 1e-6));
  EXPECT_DOUBLE_EQ(kept.node(0).radius, kept.node(1).radius);
  o.keep_measured_radii = false;
  AssignPipeModelRadii(o, &g);
  EXPECT_EQ(g.node(2).radius, 0.001);
  EXPECT_DOUBLE_EQ(g.node(1).radius, std::sqrt(2e-6));
}

TEST(PipeModelRadiiTest, TaperGrowsTheRadiusTowardTheBase) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.5});
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 1.5});
  PipeModelOptions o;
  o.default_tip_radius = 0.002;
  o.taper = 0.01;  // 1 cm per metre
  AssignPipeModelRadii(o, &g);
  EXPECT_DOUBLE_EQ(g.node(2).radius, 0.002);
  EXPECT_DOUBLE_EQ(g.node(1).radius, 0.002 + 0.01 * 1.0);
  EXPECT_DOUBLE_EQ(g.node(0).radius, 0.002 + 0.01 * 1.5);
}

TEST(PipeModelRadiiTest, OptionsValidation) {
  PipeModelOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.default_tip_radius = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("default_tip_radius"), std::string::npos) << error;
  o = PipeModelOptions();
  o.tip_radius[BranchType::kShoot] = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("tip_radius[shoot]"), std::string::npos) << error;
  o = PipeModelOptions();
  o.taper = -0.1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("taper"), std::string::npos) << error;
  PlantGraph g = RandomTree(5, 1);
  EXPECT_THROW(AssignPipeModelRadii(o, &g), std::invalid_argument);
  EXPECT_THROW(AssignPipeModelRadii(PipeModelOptions(), nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
