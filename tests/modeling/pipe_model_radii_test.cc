#include "plantkit/modeling/pipe_model_radii.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  PipeModelSummary s;
  ASSERT_TRUE(AssignPipeModelRadii(g, o, &g, &s).ok());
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
  ASSERT_TRUE(AssignPipeModelRadii(g, o, &g, nullptr).ok());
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
  PipeModelSummary s;
  ASSERT_TRUE(AssignPipeModelRadii(kept, o, &kept, &s).ok());
  EXPECT_EQ(s.num_measured_kept, 1);
  EXPECT_EQ(kept.node(2).radius, 0.005);
  EXPECT_DOUBLE_EQ(kept.node(1).radius, std::sqrt(0.005 * 0.005 + 1e-6));
  EXPECT_DOUBLE_EQ(kept.node(0).radius, kept.node(1).radius);
  o.keep_measured_radii = false;
  ASSERT_TRUE(AssignPipeModelRadii(g, o, &g, nullptr).ok());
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
  ASSERT_TRUE(AssignPipeModelRadii(g, o, &g, nullptr).ok());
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
  const PlantGraph before = g;
  PipeModelSummary s;
  s.num_nodes = -7;
  Status status = AssignPipeModelRadii(g, o, &g, &s);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find(
                "ERROR (AssignPipeModelRadii): invalid PipeModelOptions: "
                "taper = -0.1"),
            std::string::npos)
      << status.message();
  // A refusal leaves the output and the summary as they were.
  for (int i = 0; i < g.size(); ++i) EXPECT_EQ(g.node(i).radius, 0.0);
  EXPECT_EQ(s.num_nodes, -7);
  status = AssignPipeModelRadii(g, PipeModelOptions(), nullptr, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("output is null"), std::string::npos)
      << status.message();
  PlantGraph broken = g;
  broken.mutable_node(2).radius = -1.0;
  PlantGraph out;
  status = AssignPipeModelRadii(broken, PipeModelOptions(), &out, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("invalid plant: node 2 has radius -1"),
            std::string::npos)
      << status.message();
  EXPECT_TRUE(out.empty());
}

TEST(PipeModelRadiiTest, InPlaceAndOutOfPlaceAgree) {
  const PlantGraph input = RandomTree(300, 3);
  PipeModelOptions o = PipeModelOptions::FromSpecies(DefaultAppleSpecies());
  o.taper = 0.004;
  PlantGraph out = RandomTree(10, 9);  // replaced, whatever it held
  PipeModelSummary out_summary;
  ASSERT_TRUE(AssignPipeModelRadii(input, o, &out, &out_summary).ok());
  for (int i = 0; i < input.size(); ++i)
    EXPECT_EQ(input.node(i).radius, 0.0);  // the input is untouched
  PlantGraph in_place = input;
  PipeModelSummary in_place_summary;
  ASSERT_TRUE(
      AssignPipeModelRadii(in_place, o, &in_place, &in_place_summary).ok());
  PlantGraph no_summary = input;
  ASSERT_TRUE(AssignPipeModelRadii(no_summary, o, &no_summary, nullptr).ok());
  ASSERT_EQ(out.size(), input.size());
  ASSERT_EQ(in_place.size(), input.size());
  ASSERT_EQ(no_summary.size(), input.size());
  for (int i = 0; i < input.size(); ++i) {
    EXPECT_GT(out.node(i).radius, 0.0) << i;
    EXPECT_EQ(in_place.node(i).radius, out.node(i).radius) << i;
    EXPECT_EQ(no_summary.node(i).radius, out.node(i).radius) << i;
    EXPECT_EQ(in_place.node(i).radius_source, out.node(i).radius_source) << i;
    EXPECT_EQ(in_place.node(i).parent, out.node(i).parent) << i;
    EXPECT_EQ(in_place.node(i).position, out.node(i).position) << i;
  }
  EXPECT_EQ(in_place_summary.BriefReport(), out_summary.BriefReport());
  EXPECT_EQ(out_summary.num_nodes, 300);
  EXPECT_EQ(out_summary.num_assigned, 300);
}

}  // namespace
}  // namespace plantkit
