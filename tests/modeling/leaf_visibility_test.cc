#include "plantkit/modeling/canopy/leaf_visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace plantkit {
namespace {

// The stage, for tests whose inputs are valid.
LeafVisibilitySummary Optimize(const std::vector<Eigen::Vector3d>& skeleton,
                               std::vector<VisibilityLeaf>* leaves,
                               const LeafVisibilityOptions& options) {
  LeafVisibilitySummary summary;
  const Status status =
      OptimizeLeafVisibility(skeleton, options, leaves, &summary);
  EXPECT_TRUE(status.ok()) << status.message();
  return summary;
}

constexpr double kPi = 3.14159265358979323846;

// A rectangular blade from its insertion along local +X, in the local XY
// plane (normal +Z): length x width [m], two triangles.
TriangleMesh Blade(double length, double width) {
  TriangleMesh m;
  const float l = static_cast<float>(length);
  const float w = static_cast<float>(width / 2);
  m.positions = {{0, -w, 0}, {l, -w, 0}, {l, w, 0}, {0, w, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

VisibilityLeaf LeafAt(const TriangleMesh* blade,
                      double length,
                      const Eigen::Vector3d& insertion,
                      const Eigen::Quaterniond& orientation) {
  VisibilityLeaf leaf;
  leaf.shape = blade;
  leaf.insertion = insertion;
  leaf.orientation = orientation;
  leaf.centre_local = Eigen::Vector3d(length / 2, 0, 0);
  return leaf;
}

// Independent segment/triangle test in double precision (Moller-Trumbore on
// the segment parameter in [0, 1]); *near_edge is set when the crossing is
// within `eps` of the triangle's boundary or the segment's ends, where a float
// BVH may answer either way.
bool SegmentHitsTriangle(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q,
                         const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c,
                         bool* near_edge) {
  const double eps = 1e-5;
  const Eigen::Vector3d d = q - p;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-15) return false;
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  const Eigen::Vector3d k = s.cross(e1);
  const double v = d.dot(k) / det;
  const double t = e2.dot(k) / det;
  const bool inside = u >= 0 && v >= 0 && u + v <= 1 && t >= 0 && t <= 1;
  const bool close = std::abs(u) < eps || std::abs(v) < eps ||
                     std::abs(1 - u - v) < eps || std::abs(t) < eps ||
                     std::abs(1 - t) < eps;
  if (close && u > -eps && v > -eps && u + v < 1 + eps && t > -eps &&
      t < 1 + eps) {
    *near_edge = true;
  }
  return inside;
}

TEST(VisibilityHemisphere, RadiusIsTenTimesTheGroundCircle) {
  // Skeleton: a trunk up to 1.2 m and tips on a circle of radius 0.5 m
  // centred at (2, -1): the circle of the ground projection has radius 0.5.
  std::vector<Eigen::Vector3d> skeleton = {{2, -1, 0.1}, {2, -1, 1.2}};
  for (int k = 0; k < 7; ++k) {
    const double a = 2 * kPi * k / 7;
    skeleton.emplace_back(2 + 0.5 * std::cos(a), -1 + 0.5 * std::sin(a), 1.0);
  }
  for (int s = 0; s <= 3; ++s) {
    LeafVisibilityOptions options;
    options.hemisphere_subdivisions = s;
    const VisibilityHemisphere h =
        MakeVisibilityHemisphere(skeleton, {}, options);
    EXPECT_NEAR(h.enclosing_circle_radius, 0.5, 1e-9);
    EXPECT_NEAR(h.radius, 5.0, 1e-9);
    EXPECT_FALSE(h.radius_enlarged);
    EXPECT_NEAR((h.centre - Eigen::Vector3d(2, -1, 0.1)).norm(), 0.0, 1e-9);
    ASSERT_EQ(h.triangle_centres.size(), 4u << (2 * s));
    for (const Eigen::Vector3d& v : h.vertices) {
      EXPECT_NEAR((v - h.centre).norm(), 5.0, 1e-9);
      EXPECT_GE(v.z(), h.centre.z() - 1e-12);
    }
    // The triangles tile the hemisphere: their centroids point, on average,
    // half way up (mean z of a uniform hemisphere is r/2 for the surface,
    // a bit less for chord centroids).
    double mean_z = 0.0;
    for (const Eigen::Vector3d& c : h.triangle_centres) {
      mean_z += (c.z() - h.centre.z()) / h.radius;
    }
    mean_z /= h.triangle_centres.size();
    EXPECT_GT(mean_z, 0.3);
    EXPECT_LT(mean_z, 0.5);
  }
}

TEST(VisibilityHemisphere, EnlargedForATallNarrowShoot) {
  const TriangleMesh blade = Blade(0.1, 0.04);
  // A single upright shoot: the ground circle is tiny, the plant 2 m tall.
  const std::vector<Eigen::Vector3d> skeleton = {{0, 0, 0}, {0.001, 0, 2.0}};
  std::vector<VisibilityLeaf> leaves = {
      LeafAt(&blade, 0.1, {0, 0, 2.0}, Eigen::Quaterniond::Identity())};
  const VisibilityHemisphere h =
      MakeVisibilityHemisphere(skeleton, leaves, LeafVisibilityOptions());
  EXPECT_TRUE(h.radius_enlarged);
  EXPECT_GT(h.radius, 1.5 * 2.0);
}

class LeafVisibilityEngine : public ::testing::TestWithParam<RayEngine> {};

TEST_P(LeafVisibilityEngine, CountEqualsBruteForceSegmentTest) {
  const TriangleMesh blade = Blade(0.08, 0.04);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<VisibilityLeaf> leaves;
  for (int k = 0; k < 80; ++k) {
    const Eigen::Vector3d insertion(0.15 * u(rng), 0.15 * u(rng),
                                    1.0 + 0.15 * u(rng));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(
        kPi * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    leaves.push_back(LeafAt(&blade, 0.08, insertion, q));
  }
  const std::vector<Eigen::Vector3d> skeleton = {
      {0, 0, 0}, {0, 0, 1}, {0.2, 0, 1}, {-0.2, 0, 1}};
  LeafVisibilityOptions options;
  options.hemisphere_subdivisions = 3;
  const VisibilityHemisphere h =
      MakeVisibilityHemisphere(skeleton, leaves, options);
  const std::vector<int> counts = CountLeafVisibility(leaves, h, GetParam());
  ASSERT_EQ(counts.size(), leaves.size());

  // World triangles of every leaf, in double precision.
  std::vector<std::vector<Eigen::Vector3d>> world(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    for (const Eigen::Vector3f& p : blade.positions) {
      world[i].push_back(leaves[i].insertion +
                         leaves[i].orientation * p.cast<double>());
    }
  }
  long total = 0, ambiguous = 0;
  int some_hidden = 0;
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Eigen::Vector3d centre =
        leaves[i].insertion + leaves[i].orientation * leaves[i].centre_local;
    int visible = 0, unsure = 0;
    for (const Eigen::Vector3d& target : h.triangle_centres) {
      bool hit = false, near_edge = false;
      for (size_t j = 0; j < leaves.size() && !hit; ++j) {
        if (j == i) continue;
        for (size_t t = 0; t + 2 < blade.indices.size(); t += 3) {
          if (SegmentHitsTriangle(centre, target, world[j][blade.indices[t]],
                                  world[j][blade.indices[t + 1]],
                                  world[j][blade.indices[t + 2]], &near_edge)) {
            hit = true;
            break;
          }
        }
      }
      if (!hit) ++visible;
      if (near_edge) ++unsure;
    }
    EXPECT_LE(std::abs(counts[i] - visible), unsure) << "leaf " << i;
    if (visible < static_cast<int>(h.triangle_centres.size())) ++some_hidden;
    total += visible;
    ambiguous += unsure;
  }
  // The configuration is crowded enough for the test to mean something.
  EXPECT_GT(some_hidden, 40);
  EXPECT_LT(total,
            static_cast<long>(leaves.size() * h.triangle_centres.size()));
  EXPECT_LT(ambiguous, 5);
}

// A horizontal shoot along +X with leaves every 2 cm, each pointing forward
// and 20 degrees down, so each blade roofs the centre of the one before it.
std::vector<VisibilityLeaf> CrowdedShoot(const TriangleMesh* blade,
                                         double length,
                                         int n) {
  std::vector<VisibilityLeaf> leaves;
  for (int k = 0; k < n; ++k) {
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(
                                     side * 0.3, Eigen::Vector3d::UnitZ())) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(
                                     20 * kPi / 180, Eigen::Vector3d::UnitY()));
    leaves.push_back(LeafAt(blade, length, {0.02 * k, 0, 1.0}, q));
  }
  return leaves;
}

TEST_P(LeafVisibilityEngine, GreedyPassRaisesTotalOnACrowdedHorizontalShoot) {
  const double length = 0.08;
  const TriangleMesh blade = Blade(length, 0.04);
  std::vector<VisibilityLeaf> leaves = CrowdedShoot(&blade, length, 20);
  // Two leaves of a steep branch nearby only occlude.
  leaves.push_back(LeafAt(&blade, length, {0.1, 0.03, 1.05},
                          Eigen::Quaterniond::Identity()));
  leaves.back().optimize = false;
  leaves.push_back(LeafAt(&blade, length, {0.25, -0.03, 1.04},
                          Eigen::Quaterniond::Identity()));
  leaves.back().optimize = false;
  const std::vector<VisibilityLeaf> input = leaves;
  const std::vector<Eigen::Vector3d> skeleton = {
      {0, 0, 0}, {0, 0, 1}, {0.4, 0, 1}};
  LeafVisibilityOptions options;
  options.engine = GetParam();
  const VisibilityHemisphere h =
      MakeVisibilityHemisphere(skeleton, input, options);
  const LeafVisibilitySummary s = Optimize(skeleton, &leaves, options);
  SCOPED_TRACE(s.BriefReport());
  EXPECT_EQ(s.hemisphere_triangles, 64);
  EXPECT_EQ(s.leaves_optimized, 20);
  EXPECT_GT(s.total_after, s.total_before);
  EXPECT_GT(s.passes, 0);
  EXPECT_GT(s.leaves_moved, 0);
  long sum_before = 0, sum_after = 0;
  for (int c : s.before) sum_before += c;
  for (int c : s.after) sum_after += c;
  EXPECT_EQ(sum_before, s.total_before);
  EXPECT_EQ(sum_after, s.total_after);
  // The reported counts are those of the poses written back.
  EXPECT_EQ(CountLeafVisibility(leaves, h, GetParam()), s.after);
  EXPECT_EQ(CountLeafVisibility(input, h, GetParam()), s.before);
  for (size_t i = 0; i < leaves.size(); ++i) {
    const double turned =
        input[i].orientation.angularDistance(leaves[i].orientation);
    if (!leaves[i].optimize) {
      EXPECT_EQ(turned, 0.0) << "leaf " << i;
    } else {
      EXPECT_LE(turned, options.max_rotation_deg * kPi / 180 + 1e-9);
    }
    EXPECT_EQ(leaves[i].insertion, input[i].insertion);
  }
}

TEST_P(LeafVisibilityEngine, GreedyPassNeverLowersTotal) {
  const double length = 0.06;
  const TriangleMesh blade = Blade(length, 0.03);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<VisibilityLeaf> leaves;
    for (int k = 0; k < 40; ++k) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(
          kPi * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
      leaves.push_back(LeafAt(
          &blade, length, {0.1 * u(rng), 0.1 * u(rng), 1 + 0.05 * u(rng)}, q));
      leaves.back().optimize = k % 3 != 0;
    }
    LeafVisibilityOptions options;
    options.engine = GetParam();
    options.hemisphere_subdivisions = 1 + seed % 2;
    const LeafVisibilitySummary s = Optimize({}, &leaves, options);
    EXPECT_GE(s.total_after, s.total_before) << "seed " << seed;
  }
}

TEST_P(LeafVisibilityEngine, ASingleLeafSeesTheWholeSky) {
  const TriangleMesh blade = Blade(0.1, 0.05);
  std::vector<VisibilityLeaf> leaves = {
      LeafAt(&blade, 0.1, {0, 0, 1}, Eigen::Quaterniond::Identity())};
  LeafVisibilityOptions options;
  options.engine = GetParam();
  const LeafVisibilitySummary s =
      Optimize({{0, 0, 0}, {0, 0, 1}, {0.3, 0, 1}}, &leaves, options);
  EXPECT_EQ(s.total_before, 64);
  EXPECT_EQ(s.total_after, 64);
  EXPECT_EQ(s.leaves_moved, 0);
  EXPECT_TRUE(leaves[0].orientation.isApprox(Eigen::Quaterniond::Identity()));
}

INSTANTIATE_TEST_SUITE_P(BothEngines,
                         LeafVisibilityEngine,
                         ::testing::Values(RayEngine::kEmbree,
                                           RayEngine::kCgalAabb),
                         [](const ::testing::TestParamInfo<RayEngine>& info) {
                           return std::string(ToString(info.param));
                         });

TEST(LeafVisibility, SameInputSameResult) {
  const double length = 0.08;
  const TriangleMesh blade = Blade(length, 0.04);
  std::vector<VisibilityLeaf> a = CrowdedShoot(&blade, length, 16);
  std::vector<VisibilityLeaf> b = a;
  const LeafVisibilitySummary sa = Optimize({}, &a, LeafVisibilityOptions());
  const LeafVisibilitySummary sb = Optimize({}, &b, LeafVisibilityOptions());
  EXPECT_EQ(sa.after, sb.after);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].orientation.coeffs(), b[i].orientation.coeffs());
  }
}

TEST(LeafVisibility, BadInputNamesTheFieldOrLeaf) {
  const TriangleMesh blade = Blade(0.1, 0.05);
  std::vector<VisibilityLeaf> leaves = {
      LeafAt(&blade, 0.1, {0, 0, 1}, Eigen::Quaterniond::Identity()),
      LeafAt(nullptr, 0.1, {0, 0, 1}, Eigen::Quaterniond::Identity())};
  const std::vector<VisibilityLeaf> input = leaves;
  LeafVisibilitySummary summary;
  summary.passes = -7;  // left as it was on a refusal
  Status status =
      OptimizeLeafVisibility({}, LeafVisibilityOptions(), &leaves, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("leaf 1"), std::string::npos)
      << status.message();
  EXPECT_EQ(summary.passes, -7);
  leaves.pop_back();
  LeafVisibilityOptions options;
  options.hemisphere_subdivisions = 9;
  status = OptimizeLeafVisibility({}, options, &leaves, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("hemisphere_subdivisions"), std::string::npos)
      << status.message();
  EXPECT_FALSE(
      OptimizeLeafVisibility({}, LeafVisibilityOptions(), nullptr, nullptr)
          .ok());
  options = LeafVisibilityOptions();
  options.candidate_angles_deg = {0.0};
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("candidate_angles_deg"), std::string::npos);
  leaves[0].insertion.x() = std::nan("");
  status =
      OptimizeLeafVisibility({}, LeafVisibilityOptions(), &leaves, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("leaf 0"), std::string::npos)
      << status.message();
  // The leaves are left as they were.
  EXPECT_TRUE(leaves[0].orientation.coeffs() == input[0].orientation.coeffs());
}

}  // namespace
}  // namespace plantkit
