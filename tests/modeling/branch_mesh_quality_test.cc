// Mesh quality at the places real digitized plants stress it: dense nodes,
// zero-length edges and axes, branch insertions, closed axes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "plantkit/geometry/bspline_curve.h"
#include "plantkit/modeling/branch_mesh.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A trunk of `n` internodes of `step` m, radius `radius`, bending in a
// quarter circle over its length, with digitizing jitter of `jitter` m.
PlantGraph DenseTrunk(int n, double step, double radius, double jitter) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> noise(-jitter, jitter);
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d::Zero(), radius);
  const double bend = 0.5 * kPi / (n * step);  // rad per m
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 1; i <= n; ++i) {
    const double a = bend * i * step;
    p += step * Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
    const Eigen::Vector3d q = p + Eigen::Vector3d(noise(rng), noise(rng), 0);
    g.AddNode(i - 1, EdgeType::kSuccessor, q, radius);
  }
  return g;
}

struct Ring {
  Eigen::Vector3d center;
  Eigen::Vector3d normal;  // unit, along the tube
  std::vector<Eigen::Vector3d> points;
};

// The rings of a one-axis mesh written with a base cap and an oblique tip:
// [cap centre, h rim] then rings of h + 1 vertices (seam duplicated).
std::vector<Ring> RingsOf(const TriangleMesh& m, int h, int num_rings) {
  std::vector<Ring> rings(num_rings);
  for (int i = 0; i < num_rings; ++i) {
    Ring& r = rings[i];
    const int first = 1 + h + i * (h + 1);
    r.center.setZero();
    for (int j = 0; j < h; ++j) {
      r.points.push_back(m.positions[first + j].cast<double>());
      r.center += r.points.back();
    }
    r.center /= h;
    // Newell's polygon normal.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int j = 0; j < h; ++j)
      n += (r.points[j] - r.center).cross(r.points[(j + 1) % h] - r.center);
    r.normal = n.normalized();
  }
  return rings;
}

// Number of consecutive ring pairs that cross: a point of the next ring
// behind this ring's plane, or of this ring in front of the next one's.
int CrossingPairs(const std::vector<Ring>& rings) {
  int crossings = 0;
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    const Ring& a = rings[i];
    const Ring& b = rings[i + 1];
    bool crossed = false;
    for (const Eigen::Vector3d& p : b.points)
      crossed |= (p - a.center).dot(a.normal) <= 0.0;
    for (const Eigen::Vector3d& p : a.points)
      crossed |= (p - b.center).dot(b.normal) >= 0.0;
    if (crossed) {
      ADD_FAILURE() << "rings " << i << " and " << i + 1 << " of "
                    << rings.size() << " cross";
    }
    crossings += crossed;
  }
  return crossings;
}

TEST(BranchMeshQuality, DenseJitteredNodesDoNotFoldTheTube) {
  // 4 mm internodes on a 12 mm radius with 1.5 mm of digitizing jitter: the
  // interpolating spline wiggles far more per ring than the radius allows.
  const PlantGraph g = DenseTrunk(60, 0.004, 0.012, 0.0015);
  {
    // The input is hard: rings square to the interpolating spline would
    // cross in many places.
    std::vector<Eigen::Vector3d> nodes;
    for (const PlantNode& n : g.nodes()) nodes.push_back(n.position);
    const BSplineCurve curve = BSplineCurve::Through(nodes);
    int folds = 0;
    for (int i = 0; i + 1 < 240; ++i) {
      const double u0 =
          curve.parameter(i / 4) +
          (curve.parameter(i / 4 + 1) - curve.parameter(i / 4)) * (i % 4) / 4.0;
      const int k = (i + 1) / 4;
      const double u1 = k >= 60 ? 1.0
                                : curve.parameter(k) + (curve.parameter(k + 1) -
                                                        curve.parameter(k)) *
                                                           ((i + 1) % 4) / 4.0;
      const Eigen::Vector3d a = curve.Evaluate(u0), b = curve.Evaluate(u1);
      const Eigen::Vector3d ta = curve.Tangent(u0), tb = curve.Tangent(u1);
      const double sin_angle = ta.cross(tb).norm();
      folds += (b - a).dot(ta) <= 0.012 * sin_angle ||
               (b - a).dot(tb) <= 0.012 * sin_angle;
    }
    EXPECT_GT(folds, 5);
  }
  for (BranchPosture posture :
       {BranchPosture::kBend, BranchPosture::kStraight}) {
    BranchMeshOptions o;
    o.posture = posture;
    o.horizon_division = 16;
    Scene scene;
    BranchMeshSummary summary;
    ASSERT_TRUE(
        BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary).ok());
    ASSERT_EQ(scene.nodes.size(), 1u);
    const std::vector<Ring> rings =
        RingsOf(scene.MeshOf(0), 16, 60 * o.vertical_division + 1);
    EXPECT_EQ(CrossingPairs(rings), 0) << ToString(posture);
  }
}

TEST(BranchMeshQuality, DenseNodesDoNotCorrugateLongOnesStillBulge) {
  auto radius_range = [](double step) {
    PlantGraph g;
    g.AddRoot(Eigen::Vector3d::Zero(), 0.01);
    for (int i = 1; i <= 20; ++i)
      g.AddNode(i - 1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, step * i),
                0.01);
    BranchMeshOptions o;
    o.convex_ratio = 0.1;
    Scene scene;
    EXPECT_TRUE(
        BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, nullptr).ok());
    const std::vector<Ring> rings =
        RingsOf(scene.MeshOf(0), o.horizon_division, 20 * 4 + 1);
    double lo = 1e9, hi = 0.0;
    for (size_t i = 4; i + 4 < rings.size(); ++i) {  // interior nodes
      const double r = (rings[i].points[0] - rings[i].center).norm();
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    return hi / lo;
  };
  // 3 mm internodes on a 1 cm radius: the bulge scales by 3/80.
  EXPECT_LT(radius_range(0.003), 1.005);
  // 20 cm internodes: the full 10 % bulge.
  EXPECT_NEAR(radius_range(0.2), 1.1, 1e-3);
}

TEST(BranchMeshQuality, ZeroLengthEdgesMergeAndZeroLengthAxesMakeNothing) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d::Zero(), 0.02);
  g.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.5), 0.015);
  g.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.5), 0.015);
  g.AddNode(2, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 1.0), 0.01);
  // A branch whose only node sits on its bearing node: no length at all.
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(0, 0, 0.5), 0.005,
            BranchType::kLateralBranch);
  BranchMeshOptions o;
  Scene scene;
  BranchMeshSummary summary;
  const Status s =
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(summary.num_axes, 2);
  EXPECT_EQ(summary.num_meshed_axes, 1);
  EXPECT_EQ(summary.num_skipped_axes, 1);
  ASSERT_EQ(scene.nodes.size(), 1u);
  // The duplicate node is merged: 2 internodes, not 3.
  EXPECT_EQ(scene.MeshOf(0).num_triangles(),
            BranchTubeTriangleCount(o, 2, true));
}

// Signed volume of a closed, outward-oriented triangle mesh.
double Volume(const TriangleMesh& m) {
  double v = 0.0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(BranchMeshQuality, EveryAxisIsClosedAndItsBaseHidesInTheBearer) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d::Zero(), 0.03);
  g.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.6), 0.03);
  g.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 1.2), 0.03);
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(0.4, 0, 0.6), 0.01,
            BranchType::kLateralBranch);
  g.AddNode(3, EdgeType::kSuccessor, Eigen::Vector3d(0.8, 0, 0.6), 0.01,
            BranchType::kLateralBranch);
  BranchMeshOptions o;
  o.posture = BranchPosture::kStraight;
  o.convex_ratio = 0.0;
  o.tip_cut_angle_deg = 0.0;
  o.horizon_division = 24;
  Scene scene;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, nullptr).ok());
  ASSERT_EQ(scene.nodes.size(), 2u);
  // Closed cylinders: the volume of their 24-gon prisms.
  const double polygon = 12.0 * std::sin(2.0 * kPi / 24.0);
  EXPECT_NEAR(Volume(scene.MeshOf(0)), polygon * 0.03 * 0.03 * 1.2, 1e-6);
  // The lateral runs from the trunk's axis (its insertion node) to its tip.
  const TriangleMesh& lateral = scene.MeshOf(1);
  EXPECT_EQ(lateral.num_triangles(), BranchTubeTriangleCount(o, 2, true));
  EXPECT_NEAR(Volume(lateral), polygon * 0.01 * 0.01 * 0.8, 1e-7);
  // Its base cap (centre and rim, the first h + 1 vertices) lies inside the
  // trunk: within the trunk's radius of the trunk's axis.
  for (int k = 0; k <= o.horizon_division; ++k) {
    const Eigen::Vector3f p = lateral.positions[k];
    EXPECT_LT(std::hypot(p.x(), p.y()), 0.03) << k;
  }
  o.cap_branch_bases = false;
  Scene open;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &open, nullptr).ok());
  EXPECT_EQ(open.MeshOf(1).num_triangles(),
            BranchTubeTriangleCount(o, 2, false));
}

}  // namespace
}  // namespace plantkit
