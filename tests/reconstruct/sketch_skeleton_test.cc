#include "plantkit/reconstruct/sketch_skeleton.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

SketchStroke Stroke(std::vector<Eigen::Vector2d> pts,
                    BranchType type,
                    bool typed = true) {
  SketchStroke s;
  s.points = std::move(pts);
  s.branch_type = type;
  s.has_type = typed;
  return s;
}

// A straight 2 m trunk with n main branches alternating left/right, each at
// `angle_deg` to the trunk, 0.6 m long, optionally with two laterals each.
std::vector<SketchStroke> FlatTree(int n,
                                   double angle_deg,
                                   bool laterals,
                                   double gap = 0.0) {
  std::vector<SketchStroke> s;
  s.push_back(Stroke({{0, 0}, {0, 1}, {0, 2}}, BranchType::kTrunk));
  const double a = angle_deg * kPi / 180;
  for (int i = 0; i < n; ++i) {
    const double z = 0.4 + 1.4 * i / n;
    const double side = i % 2 ? -1 : 1;
    const Eigen::Vector2d base(0, z), dir(side * std::sin(a), std::cos(a));
    s.push_back(Stroke({base, base + 0.3 * dir, base + 0.6 * dir},
                       BranchType::kMainBranch));
  }
  if (laterals) {
    for (int i = 0; i < n; ++i) {
      const double z = 0.4 + 1.4 * i / n;
      const double side = i % 2 ? -1 : 1;
      const Eigen::Vector2d dir(side * std::sin(a), std::cos(a));
      const Eigen::Vector2d perp(-dir.y(), dir.x());
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector2d base =
            Eigen::Vector2d(0, z) + (0.2 + 0.25 * k) * dir;
        const Eigen::Vector2d ldir = (dir + (k ? -1 : 1) * perp).normalized();
        s.push_back(
            Stroke({base, base + 0.15 * ldir}, BranchType::kLateralBranch));
      }
    }
  }
  return s;
}

PlantGraph Build(const std::vector<SketchStroke>& s) {
  PlantGraph g;
  const Status st = SkeletonFromStrokes(s, "test", SketchSkeletonOptions(), &g);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return g;
}

Eigen::Vector3d AxisDirection(const PlantGraph& g, const Axis& axis) {
  return (g.node(axis.nodes.back()).position - g.node(axis.base_node).position)
      .normalized();
}

double AxisLength(const PlantGraph& g, const Axis& axis) {
  double len =
      (g.node(axis.nodes.front()).position - g.node(axis.base_node).position)
          .norm();
  for (size_t i = 1; i < axis.nodes.size(); ++i)
    len += (g.node(axis.nodes[i]).position - g.node(axis.nodes[i - 1]).position)
               .norm();
  return len;
}

TEST(SketchSkeletonTest, FlatSkeletonInXZPlane) {
  const PlantGraph g = Build(FlatTree(4, 50, false));
  EXPECT_EQ(g.Axes().size(), 5u);
  for (const PlantNode& n : g.nodes()) EXPECT_EQ(n.position.y(), 0.0);
  EXPECT_EQ(g.node(0).position, Eigen::Vector3d::Zero());
  // Insertions split the trunk's segments: 3 drawn points + 4 insertion nodes.
  EXPECT_EQ(g.Axes()[0].nodes.size(), 7u);
  EXPECT_EQ(g.MaxBranchOrder(), 1);
}

TEST(SketchSkeletonTest, MainBranchesEvenlySpacedKeepAngleAndLength) {
  for (const auto& [n, gap] : std::vector<std::pair<int, double>>{
           {3, 0.0}, {4, 0.0}, {7, 0.0}, {12, 0.0}, {6, 0.0005}, {6, 0.003}}) {
    PlantGraph g = Build(FlatTree(n, 50, false, gap));
    const std::vector<Axis> before_axes = g.Axes();
    std::vector<double> angle_before, len_before;
    for (size_t a = 1; a < before_axes.size(); ++a) {
      angle_before.push_back(std::acos(AxisDirection(g, before_axes[a]).z()));
      len_before.push_back(AxisLength(g, before_axes[a]));
    }
    LiftOptions o;
    o.random_share = 0;
    LiftSummary sum;
    ASSERT_TRUE(LiftSketchSkeleton(o, &g, &sum).ok());
    const std::vector<Axis> axes = g.Axes();
    std::vector<double> az;
    for (size_t a = 1; a < axes.size(); ++a) {
      const Eigen::Vector3d d = AxisDirection(g, axes[a]);
      az.push_back(std::atan2(d.y(), d.x()));
      EXPECT_NEAR(std::acos(d.z()), angle_before[a - 1], 1e-9)
          << "n " << n << " gap " << gap;
      EXPECT_NEAR(AxisLength(g, axes[a]), len_before[a - 1], 1e-9);
    }
    // Axes() lists main branches in trunk order: consecutive ones 360/n apart.
    for (size_t i = 1; i < az.size(); ++i) {
      const double step = std::remainder(az[i] - az[i - 1], 2 * kPi);
      EXPECT_NEAR(std::abs(step), 2 * kPi / n, 1e-9)
          << "n " << n << " gap " << gap << " i " << i;
      if (n > 2) {
        const double first = std::remainder(az[1] - az[0], 2 * kPi);
        EXPECT_NEAR(
            step, first,
            gap > 0 ? kPi / 90 : 1e-9);  // same turning sense throughout
      }
    }
  }
}

TEST(SketchSkeletonTest, RandomShareOnFewBranchesIsMetOnAverage) {
  // 5 main branches, share 10 %: 0.5 branch per plant. Over 400 seeds each
  // plant turns 0 or 1 branch and the mean is 0.5 (binomial sd 0.025).
  const int seeds = 400;
  int total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    PlantGraph g = Build(FlatTree(5, 45, false));
    LiftOptions o;
    o.random_share = 0.1;
    o.seed = static_cast<unsigned>(seed);
    LiftSummary sum;
    ASSERT_TRUE(LiftSketchSkeleton(o, &g, &sum).ok());
    ASSERT_GE(sum.randomized_branches, 0);
    ASSERT_LE(sum.randomized_branches, 1);
    total += sum.randomized_branches;
  }
  EXPECT_NEAR(static_cast<double>(total) / seeds, 0.5, 0.1);
}

TEST(SketchSkeletonTest, RandomShareBoundedAndSeeded) {
  const int n = 40;
  PlantGraph even = Build(FlatTree(n, 45, false));
  LiftOptions off;
  off.random_share = 0;
  ASSERT_TRUE(LiftSketchSkeleton(off, &even).ok());
  PlantGraph a = Build(FlatTree(n, 45, false)),
             b = Build(FlatTree(n, 45, false));
  LiftOptions on;
  on.random_share = 0.1;
  on.random_bound_deg = 5;
  on.seed = 7;
  LiftSummary sum;
  ASSERT_TRUE(LiftSketchSkeleton(on, &a, &sum).ok());
  ASSERT_TRUE(LiftSketchSkeleton(on, &b).ok());
  EXPECT_EQ(sum.randomized_branches, 4);
  int moved = 0;
  const auto axes = a.Axes();
  for (size_t i = 1; i < axes.size(); ++i) {
    const Eigen::Vector3d da = AxisDirection(a, axes[i]),
                          de = AxisDirection(even, axes[i]);
    const double diff = std::abs(std::remainder(
        std::atan2(da.y(), da.x()) - std::atan2(de.y(), de.x()), 2 * kPi));
    if (diff > 1e-9) ++moved;
    EXPECT_LE(diff, 5 * kPi / 180 + 1e-9);
  }
  EXPECT_GE(moved, 1);
  EXPECT_LE(moved, 4);  // at most 10 %
  for (int i = 0; i < a.size(); ++i)
    EXPECT_EQ(a.node(i).position, b.node(i).position);
  PlantGraph c = Build(FlatTree(n, 45, false));
  on.seed = 8;
  ASSERT_TRUE(LiftSketchSkeleton(on, &c).ok());
  bool differs = false;
  for (int i = 0; i < a.size(); ++i)
    differs |= a.node(i).position != c.node(i).position;
  EXPECT_TRUE(differs);
}

TEST(SketchSkeletonTest, SideBranchesKeepAngleToParentAndLengths) {
  PlantGraph g = Build(FlatTree(5, 55, true));
  auto angles_to_parent = [](const PlantGraph& p) {
    std::vector<double> out;
    const auto axes = p.Axes();
    for (size_t a = 1; a < axes.size(); ++a) {
      if (axes[a].order != 2) continue;
      const Axis& bearer = axes[axes[a].parent_axis];
      const Eigen::Vector3d t = AxisDirection(p, bearer);  // straight bearer
      out.push_back(std::acos(AxisDirection(p, axes[a]).dot(t)));
    }
    return out;
  };
  auto lengths = [](const PlantGraph& p) {
    std::vector<double> out;
    for (int i = 1; i < p.size(); ++i) out.push_back(p.InternodeLength(i));
    return out;
  };
  const auto ang0 = angles_to_parent(g);
  const auto len0 = lengths(g);
  ASSERT_EQ(ang0.size(), 10u);
  LiftOptions o;
  o.random_share = 0;
  ASSERT_TRUE(LiftSketchSkeleton(o, &g).ok());
  const auto ang1 = angles_to_parent(g);
  const auto len1 = lengths(g);
  for (size_t i = 0; i < ang0.size(); ++i) EXPECT_NEAR(ang1[i], ang0[i], 1e-9);
  for (size_t i = 0; i < len0.size(); ++i) EXPECT_NEAR(len1[i], len0[i], 1e-9);
  // The two laterals of each main branch end up on opposite sides of it (2 ->
  // 180 deg).
  const auto axes = g.Axes();
  for (size_t a = 1; a < axes.size(); ++a) {
    if (axes[a].order != 1) continue;
    std::vector<Eigen::Vector3d> dirs;
    const Eigen::Vector3d t = AxisDirection(g, axes[a]);
    for (size_t c = 1; c < axes.size(); ++c) {
      if (axes[c].parent_axis != static_cast<int>(a)) continue;
      Eigen::Vector3d d = AxisDirection(g, axes[c]);
      dirs.push_back((d - d.dot(t) * t).normalized());
    }
    ASSERT_EQ(dirs.size(), 2u);
    EXPECT_NEAR(dirs[0].dot(dirs[1]), -1.0, 1e-9);
  }
  // The skeleton is no longer flat.
  double max_y = 0;
  for (const PlantNode& n : g.nodes())
    max_y = std::max(max_y, std::abs(n.position.y()));
  EXPECT_GT(max_y, 0.1);
}

TEST(SketchSkeletonTest, AttachmentRulesAndErrors) {
  // A reversed stroke (drawn tip first) and an untyped stroke typed by order.
  std::vector<SketchStroke> s;
  s.push_back(Stroke({{0, 0}, {0, 2}}, BranchType::kTrunk));
  s.push_back(Stroke({{0.5, 1.5}, {0, 1}}, BranchType::kMainBranch));
  s.push_back(Stroke({{0.25, 1.25}, {0.3, 1.0}}, BranchType::kTrunk, false));
  PlantGraph g;
  SketchSkeletonSummary sum;
  ASSERT_TRUE(
      SkeletonFromStrokes(s, "t", SketchSkeletonOptions(), &g, &sum).ok());
  EXPECT_EQ(sum.reversed_strokes, 1);
  EXPECT_EQ(sum.typed_by_order, 1);
  const auto axes = g.Axes();
  ASSERT_EQ(axes.size(), 3u);
  EXPECT_EQ(axes[2].branch_type, BranchType::kLateralBranch);
  EXPECT_EQ(axes[2].order, 2);
  // A main branch far from the trunk names itself.
  s.resize(1);
  SketchStroke far = Stroke({{1, 1}, {2, 2}}, BranchType::kMainBranch);
  far.id = "lost";
  far.index = 1;
  far.line = 12;
  s.push_back(far);
  const Status st =
      SkeletonFromStrokes(s, "f.svg", SketchSkeletonOptions(), &g);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("stroke 1 (id 'lost', line 12)"),
            std::string::npos)
      << st.message();
  // A typed shoot may not attach to a typed shoot only, lower order needed.
  std::vector<SketchStroke> t;
  t.push_back(Stroke({{0, 0}, {0, 2}}, BranchType::kTrunk));
  t.push_back(Stroke({{0, 1}, {1, 1}}, BranchType::kShoot));
  t.push_back(Stroke({{1, 1}, {1.3, 1.5}}, BranchType::kShoot));
  EXPECT_FALSE(SkeletonFromStrokes(t, "s", SketchSkeletonOptions(), &g).ok());
  // Two trunks.
  t[2] = Stroke({{0, 1}, {0.1, 1.5}}, BranchType::kTrunk);
  EXPECT_NE(SkeletonFromStrokes(t, "s", SketchSkeletonOptions(), &g)
                .message()
                .find("second trunk"),
            std::string::npos);
}

}  // namespace
}  // namespace plantkit
