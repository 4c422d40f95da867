#include "plantkit/reconstruct/cloud_skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <unordered_map>

#include "plantkit/reconstruct/skeleton_metrics.h"
#include "synthetic_tree.h"

namespace plantkit {
namespace {

using testing::SyntheticScanOptions;
using testing::SyntheticTreeScan;
using testing::SyntheticTreeSkeleton;

// One connected tree with positive radii that never grow toward the tips.
void ExpectInvariants(const PlantGraph& g) {
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(g.node(0).parent, -1);
  for (int i = 1; i < g.size(); ++i) {
    ASSERT_GE(g.node(i).parent, 0);
    ASSERT_LT(g.node(i).parent, i);
    EXPECT_GT(g.node(i).radius, 0.0) << "node " << i;
    EXPECT_LE(g.node(i).radius, g.node(g.node(i).parent).radius + 1e-12)
        << "node " << i;
  }
  EXPECT_GT(g.node(0).radius, 0.0);
}

struct Scores {
  SkeletonMetrics found, truth;
  NodeDistances to_truth, from_truth;
};

Scores Score(const PlantGraph& found, const PlantGraph& truth) {
  return {ComputeSkeletonMetrics(found), ComputeSkeletonMetrics(truth),
          NodeToSkeletonDistances(found, truth),
          NodeToSkeletonDistances(truth, found)};
}

// Tolerances at scale 1 (a 5 m tree, 14k points, spacing 8 mm, bin 4 cm):
// every true branch found (18 of 18, at most 2 spurious), node RMSD to the
// true axes <= 4 cm both ways, total length within 10 %, DBH within 10 %.
void ExpectMatchesTruth(const Scores& s, double scale) {
  EXPECT_GE(s.found.branches, s.truth.branches);
  EXPECT_LE(s.found.branches, s.truth.branches + 2);
  EXPECT_NEAR(s.found.tips, s.truth.tips, 2);
  EXPECT_LE(s.to_truth.rmsd, 0.04 * scale);
  EXPECT_LE(s.from_truth.rmsd, 0.04 * scale);
  EXPECT_NEAR(s.found.total_length / s.truth.total_length, 1.0, 0.10);
}

TEST(CloudSkeletonTest, SyntheticTreeWithNoiseGapsAndUnevenDensity) {
  const PlantGraph truth = SyntheticTreeSkeleton();
  const PointCloud cloud = SyntheticTreeScan(SyntheticScanOptions());
  PlantGraph g;
  CloudSkeletonSummary summary;
  ASSERT_TRUE(
      SkeletonFromCloud(cloud, CloudSkeletonOptions(), &g, &summary).ok());
  ExpectInvariants(g);
  EXPECT_GE(summary.bridged_parts, 1);  // the trunk gap
  const Scores s = Score(g, truth);
  ExpectMatchesTruth(s, 1.0);
  ASSERT_TRUE(s.found.has_dbh);
  EXPECT_NEAR(s.found.dbh / s.truth.dbh, 1.0, 0.10)
      << "true " << s.truth.dbh << " found " << s.found.dbh;
  EXPECT_NEAR(s.found.volume / s.truth.volume, 1.0, 0.25)
      << "true " << s.truth.volume << " found " << s.found.volume;
  EXPECT_EQ(g.node(0).branch_type, BranchType::kTrunk);
  EXPECT_GE(s.found.max_order, 2);
  std::cerr << summary.BriefReport() << "\n";
}

TEST(CloudSkeletonTest, DenseScanStillBridgesTheTrunkOcclusionGap) {
  // At 1e5 points the point spacing is a few millimetres, so a gap bound tied
  // only to the spacing would fall below the 12 cm occlusion gap in the trunk
  // and the cloud would be refused as two plants.
  const PlantGraph truth = SyntheticTreeSkeleton();
  SyntheticScanOptions o;
  o.target_points = 100000;
  PlantGraph g;
  CloudSkeletonSummary summary;
  const Status st = SkeletonFromCloud(SyntheticTreeScan(o),
                                      CloudSkeletonOptions(), &g, &summary);
  ASSERT_TRUE(st.ok()) << st.message();
  ExpectInvariants(g);
  EXPECT_GE(summary.bridged_parts, 1);
  EXPECT_GT(summary.max_gap, 0.12);
  ExpectMatchesTruth(Score(g, truth), 1.0);
}

TEST(CloudSkeletonTest, SameTopologyFromSeedlingToTallTree) {
  for (double scale : {0.006, 5.0}) {  // 3 cm and 25 m
    SCOPED_TRACE(scale);
    SyntheticScanOptions o;
    o.scale = scale;
    o.offset = Eigen::Vector3d(0.3, -0.2, 0.1) * scale;
    const PlantGraph truth = SyntheticTreeSkeleton(scale);
    PlantGraph g;
    CloudSkeletonSummary summary;
    ASSERT_TRUE(SkeletonFromCloud(SyntheticTreeScan(o), CloudSkeletonOptions(),
                                  &g, &summary)
                    .ok());
    ExpectInvariants(g);
    PlantGraph shifted = truth;
    for (int i = 0; i < shifted.size(); ++i) {
      shifted.mutable_node(i).position += o.offset;
    }
    ExpectMatchesTruth(Score(g, shifted), scale);
    EXPECT_NEAR(summary.bin_width / scale, 0.04, 0.01);
  }
}

TEST(CloudSkeletonTest, GeoreferencedCloudIsRecentredAndOriginRecorded) {
  SyntheticScanOptions o;
  o.offset = Eigen::Vector3d(512345.25, 5412345.5, 231.0);
  PlantGraph g;
  CloudSkeletonSummary summary;
  ASSERT_TRUE(SkeletonFromCloud(SyntheticTreeScan(o), CloudSkeletonOptions(),
                                &g, &summary)
                  .ok());
  ASSERT_TRUE(summary.recentred);
  EXPECT_NEAR(summary.origin.x(), 512345.0, 1.0);
  EXPECT_NEAR(summary.origin.y(), 5412346.0, 1.0);
  EXPECT_EQ(summary.origin.z(), std::floor(summary.origin.z()));
  EXPECT_NEAR(summary.origin.z(), 230.5, 1.0);
  EXPECT_LT(g.node(0).position.norm(), 5.0);
  ASSERT_EQ(g.node(0).features.count("local_origin_m"), 1u);
  PlantGraph back = g;
  for (int i = 0; i < back.size(); ++i) {
    back.mutable_node(i).position += summary.origin - o.offset;
  }
  ExpectMatchesTruth(Score(back, SyntheticTreeSkeleton()), 1.0);
}

// A stem of radius 15 cm whose bark widens above breast height (2.0 m to
// 3.2 m, to 25 cm, then down to 12 cm at 4 m: the fork zone of co-dominant
// stems or a swelling), scanned all round with 3 mm noise. The fits along the
// swelling are good cylinders, so only the non-increasing pass can let them
// reach the DBH. On aRchi's Tree_1 TLS cloud (TreeQSM DBH 49.4 cm, a circle
// through the points at 1.3 m 56 cm) such a fork zone lifted the lower 5.7 m
// of the stem from its fits (27-29 cm radius) to 32 cm: DBH 63.9 cm.
TEST(CloudSkeletonTest, SwellingAboveBreastHeightDoesNotLiftTheDbh) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> turn(0.0, 2 * M_PI);
  std::normal_distribution<double> noise(0.0, 0.003);
  const auto radius_at = [](double z) {
    if (z < 2.0) return 0.15;
    if (z < 3.2) return 0.15 + 0.10 * (z - 2.0) / 1.2;
    if (z < 4.0) return 0.25 - 0.13 * (z - 3.2) / 0.8;
    return 0.12;
  };
  PointCloud cloud;
  for (int ring = 0; ring < 600; ++ring) {  // 1 cm apart, 6 m
    const double z = 0.01 * ring, r = radius_at(z);
    const int count = static_cast<int>(2 * M_PI * r * 60);  // 6000 per m^2
    for (int c = 0; c < count; ++c) {
      const double t = turn(rng);
      cloud.positions.push_back(Eigen::Vector3d(r * std::cos(t) + noise(rng),
                                                r * std::sin(t) + noise(rng),
                                                z + noise(rng)));
    }
  }
  PlantGraph g;
  CloudSkeletonSummary summary;
  ASSERT_TRUE(
      SkeletonFromCloud(cloud, CloudSkeletonOptions(), &g, &summary).ok());
  ExpectInvariants(g);
  const SkeletonMetrics m = ComputeSkeletonMetrics(g);
  ASSERT_TRUE(m.has_dbh);
  EXPECT_NEAR(m.dbh, 0.30, 0.015) << summary.BriefReport();
  // The stem above the swelling keeps its own radius.
  for (int i = 0; i < g.size(); ++i) {
    const PlantNode& n = g.node(i);
    if (n.branch_type == BranchType::kTrunk && n.position.z() > 4.3 &&
        n.position.z() < 5.5) {
      EXPECT_NEAR(n.radius, 0.12, 0.015) << "node " << i;
    }
  }
}

// Leaves around the branch ends of the synthetic tree, dense enough to touch:
// 2.5 cm discs of 6 points, 1,200 per metre of twig, their centres within
// 20 cm of every main branch beyond 0.56 m from the trunk axis and of every
// lateral (85k leaf points beside 15k bark points). A
// geodesic level set of this crown is one band across a main branch and its
// laterals; its centroid lies in the air between them.
PointCloud WithFoliage(PointCloud cloud,
                       const PlantGraph& truth,
                       unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const auto in_ball = [&](double r) {
    for (;;) {
      const Eigen::Vector3d v(uni(rng), uni(rng), uni(rng));
      if (v.squaredNorm() <= 1.0) return Eigen::Vector3d(r * v);
    }
  };
  for (int i = 1; i < truth.size(); ++i) {
    const PlantNode& n = truth.node(i);
    const PlantNode& p = truth.node(n.parent);
    if (n.branch_type == BranchType::kTrunk) continue;
    if (n.branch_type == BranchType::kMainBranch &&
        std::hypot(n.position.x(), n.position.y()) < 0.56) {
      continue;  // inner part of a main branch: bare
    }
    const double len = (n.position - p.position).norm();
    const int leaves = static_cast<int>(std::round(1200 * len));
    for (int l = 0; l < leaves; ++l) {
      const double t = 0.5 * (uni(rng) + 1.0);
      const Eigen::Vector3d centre =
          p.position + t * (n.position - p.position) + in_ball(0.20);
      const Eigen::Vector3d normal = in_ball(1.0).normalized();
      const Eigen::Vector3d e1 =
          normal.cross(Eigen::Vector3d::UnitX()).normalized();
      const Eigen::Vector3d e2 = normal.cross(e1);
      for (int k = 0; k < 6; ++k) {
        double a, b;
        do {
          a = uni(rng);
          b = uni(rng);
        } while (a * a + b * b > 1.0);
        cloud.positions.push_back(centre + 0.025 * (a * e1 + b * e2));
      }
    }
  }
  return cloud;
}

TEST(CloudSkeletonTest, DenseFoliageGivesNoLongChords) {
  const PlantGraph truth = SyntheticTreeSkeleton();
  const PointCloud cloud =
      WithFoliage(SyntheticTreeScan(SyntheticScanOptions()), truth, 3);
  PlantGraph g;
  CloudSkeletonSummary summary;
  CloudSkeletonOptions options;
  // Twigs into the leaves are not branches: prune below 0.4 m (the true
  // laterals are 0.6 m long).
  options.min_branch_length = 0.4;
  ASSERT_TRUE(SkeletonFromCloud(cloud, options, &g, &summary).ok());
  ExpectInvariants(g);
  std::vector<double> edges;
  for (int i = 1; i < g.size(); ++i) {
    edges.push_back(
        (g.node(i).position - g.node(g.node(i).parent).position).norm());
  }
  std::sort(edges.begin(), edges.end());
  const double w = summary.bin_width;
  int over4 = 0;
  for (double e : edges) over4 += e > 4 * w;
  const SkeletonMetrics m = ComputeSkeletonMetrics(g);
  const SkeletonMetrics t = ComputeSkeletonMetrics(truth);
  const NodeDistances from_truth = NodeToSkeletonDistances(truth, g);
  std::cerr << summary.BriefReport() << "\nlongest edge " << edges.back()
            << " m = " << edges.back() / w << " bins, median "
            << edges[edges.size() / 2] << " m, " << over4
            << " edges > 4 bins; branches " << m.branches << " (true "
            << t.branches << "), length " << m.total_length << " m (true "
            << t.total_length << "), true nodes to skeleton RMSD "
            << from_truth.rmsd << " m\n";
  // Seeds 3-7, before the split by the shortest-path tree: longest edge
  // 9.7-10.7 bins, 13-30 edges over 4 bins (seed 3: 10.5 and 28); after:
  // 5.6-6.4 bins, 5-14 edges (seed 3: 6.0 and 12).
  EXPECT_LE(edges.back(), 8 * w);
  EXPECT_LE(over4, 16);
  // The leaves add twigs (55-62 branches before, 62-73 after, on seeds
  // 3-7; 18 true), and the true axes stay on the skeleton (true nodes to
  // it: RMSD 4.5-4.9 cm after, 4.8-5.4 cm before).
  EXPECT_GE(m.branches, t.branches);
  EXPECT_LE(m.branches, 5 * t.branches);
  EXPECT_LE(from_truth.rmsd, 0.06);
}

// A 10 m tree whose six 3 m side branches carry four twigs each (0.8-1.0 m,
// radius 1.2 cm), scanned densely and then space-subsampled to one point per
// 5 cm, as aRchi's TLS trees are (Tree_1: nearest-neighbour distances q25
// 5.04 cm, median 5.2 cm): a twig is a string of points 5 cm apart, the bin
// 26 cm.
PlantGraph TwigTreeSkeleton(double twig_length = 0.8) {
  PlantGraph g;
  std::vector<int> trunk{g.AddRoot(Eigen::Vector3d::Zero(), 0.25)};
  for (int i = 1; i <= 20; ++i) {
    const double z = 0.5 * i;
    trunk.push_back(g.AddNode(trunk.back(), EdgeType::kSuccessor,
                              Eigen::Vector3d(0.02 * std::sin(z), 0, z),
                              0.25 - 0.017 * z));
  }
  const double golden = 137.5 * M_PI / 180.0;
  for (int b = 0; b < 6; ++b) {
    const int at = trunk[8 + 2 * b];  // 4 m to 9 m
    const double az = b * golden, incl = 60.0 * M_PI / 180.0;
    const Eigen::Vector3d dir(std::sin(incl) * std::cos(az),
                              std::sin(incl) * std::sin(az), std::cos(incl));
    const Eigen::Vector3d across =
        dir.cross(Eigen::Vector3d::UnitZ()).normalized();
    std::vector<int> axis{at};
    for (int s = 1; s <= 12; ++s) {
      const double t = s / 12.0;
      axis.push_back(g.AddNode(
          axis.back(), s == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
          g.node(at).position + 3.0 * t * dir, 0.06 - 0.035 * t,
          BranchType::kMainBranch));
    }
    for (int l = 0; l < 4; ++l) {
      const int on = axis[2 + 3 * l];  // 0.5, 1.25, 2.0, 2.75 m along
      const double side = l % 2 == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d tdir =
          (0.4 * dir + 0.8 * side * across + 0.45 * Eigen::Vector3d::UnitZ())
              .normalized();
      // 0.8 - 1.0 m by default
      const double len = twig_length + 0.05 * ((l + b) % 5);
      int prev = on;
      for (int s = 1; s <= 4; ++s) {
        prev =
            g.AddNode(prev, s == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                      g.node(on).position + len * s / 4.0 * tdir,
                      0.012 - 0.0015 * s, BranchType::kLateralBranch);
      }
    }
  }
  return g;
}

PointCloud SubsampledBarkScan(const PlantGraph& g,
                              double spacing,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 0.004);
  PointCloud dense;
  for (int i = 1; i < g.size(); ++i) {
    const PlantNode& n = g.node(i);
    const PlantNode& p = g.node(n.parent);
    const Eigen::Vector3d a = p.position, b = n.position;
    const double len = (b - a).norm();
    const Eigen::Vector3d d = (b - a) / len;
    const Eigen::Vector3d e1 =
        d.cross(std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ()
                                      : Eigen::Vector3d::UnitX())
            .normalized();
    const Eigen::Vector3d e2 = d.cross(e1);
    const double t0 =
        n.edge == EdgeType::kBranch ? std::min(0.9, p.radius / len) : 0.0;
    // ~40 points per spacing^2 of bark, at least 8 per spacing of axis.
    const double r_mean = 0.5 * (n.radius + p.radius);
    const int count =
        static_cast<int>((1 - t0) * len / spacing *
                         std::max(8.0, 40.0 * 2 * M_PI * r_mean / spacing));
    for (int c = 0; c < count; ++c) {
      const double t = t0 + (1 - t0) * uni(rng);
      const double theta = 2 * M_PI * uni(rng);
      const double r = p.radius + (n.radius - p.radius) * t;
      dense.positions.push_back(
          a + t * (b - a) + r * (std::cos(theta) * e1 + std::sin(theta) * e2) +
          Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
    }
  }
  std::shuffle(dense.positions.begin(), dense.positions.end(), rng);
  // Space subsampling: a point is kept when no kept point is nearer than
  // `spacing` (checked in the 27 cells of a spacing grid).
  std::unordered_map<long long, std::vector<Eigen::Vector3d>> cells;
  const auto key = [&](const Eigen::Vector3i& c) {
    return ((static_cast<long long>(c.x()) + 4096) << 26) |
           ((static_cast<long long>(c.y()) + 4096) << 13) |
           (static_cast<long long>(c.z()) + 4096);
  };
  PointCloud out;
  for (const Eigen::Vector3d& q : dense.positions) {
    const Eigen::Vector3i c = (q / spacing).array().floor().cast<int>();
    bool free = true;
    for (int dx = -1; dx <= 1 && free; ++dx)
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dz = -1; dz <= 1 && free; ++dz) {
          const auto it = cells.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (const Eigen::Vector3d& o : it->second) {
            if ((o - q).norm() < spacing) {
              free = false;
              break;
            }
          }
        }
    if (!free) continue;
    cells[key(c)].push_back(q);
    out.positions.push_back(q);
  }
  return out;
}

TEST(CloudSkeletonTest, ShortTwigsAtCoarseSpacingAreFound) {
  const PlantGraph truth = TwigTreeSkeleton();
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const PointCloud cloud = SubsampledBarkScan(truth, 0.05, seed);
    PlantGraph g;
    CloudSkeletonSummary summary;
    ASSERT_TRUE(
        SkeletonFromCloud(cloud, CloudSkeletonOptions(), &g, &summary).ok());
    ExpectInvariants(g);
    const Scores s = Score(g, truth);
    std::cerr << summary.BriefReport() << "\nbranches " << s.found.branches
              << " (true " << s.truth.branches << "), length "
              << s.found.total_length << " m (true " << s.truth.total_length
              << "), RMSD " << s.to_truth.rmsd << " / " << s.from_truth.rmsd
              << " m\n";
    // Pruned at 4 bins from the junction's centroid: 5-6 of 30 branches,
    // length 28.6-29.6 m (-42 %). Beyond bark + radius by 1.5 bins: 20-22,
    // 38.3-39.8 m (seeds 1-3); with the fine bin on the twig strings: 23-25,
    // 41.2-41.6 m.
    EXPECT_GE(s.found.branches, 0.6 * s.truth.branches);
    EXPECT_LE(s.found.branches, s.truth.branches + 2);
    EXPECT_GE(s.found.total_length, 0.7 * s.truth.total_length);
    EXPECT_LE(s.found.total_length, 1.1 * s.truth.total_length);
    // Whatever is found lies on the wood.
    EXPECT_LE(s.to_truth.rmsd, 0.05);
    // The stem ends where its points end (10 m), not at the centroid of its
    // last level set half a bin (13 cm) below.
    double top = 0.0;
    for (int i = 0; i < g.size(); ++i) {
      const Eigen::Vector3d& q = g.node(i).position;
      if (std::hypot(q.x(), q.y()) < 0.3) {  // on the stem
        top = std::max(top, q.z());
      }
    }
    EXPECT_NEAR(top, 10.0, 0.05);
    ASSERT_TRUE(s.found.has_dbh);
    EXPECT_NEAR(s.found.dbh / s.truth.dbh, 1.0, 0.05);
  }
}

// Distance from q to the segment ab.
double SegmentDistance(const Eigen::Vector3d& q,
                       const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - a - t * ab).norm();
}

// The twig tree with shorter twigs (0.6-0.8 m, about 2.5-3 coarse bins),
// space-subsampled to 5 cm; the twigs of the odd side branches end in
// foliage: leaves as scattered points (not subsampled, as a leafy scan is
// not), 260 per twig uniformly within 25 cm of its outer half, a density
// whose own nearest-neighbour distances are about the bark's 5 cm.
// Returns the cloud; *leafy_twigs and *bare_twigs get each twig's (base,
// tip).
PointCloud HalfLeafyTwigScan(
    const PlantGraph& truth,
    unsigned seed,
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>* leafy_twigs,
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>* bare_twigs) {
  PointCloud cloud = SubsampledBarkScan(truth, 0.05, seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int side_branch = -1;
  for (int i = 1; i < truth.size(); ++i) {
    const PlantNode& n = truth.node(i);
    if (n.branch_type == BranchType::kMainBranch &&
        n.edge == EdgeType::kBranch) {
      ++side_branch;
    }
    if (n.branch_type != BranchType::kLateralBranch ||
        n.edge != EdgeType::kBranch) {
      continue;
    }
    int tip = i;
    while (tip + 1 < truth.size() && truth.node(tip + 1).parent == tip &&
           truth.node(tip + 1).edge == EdgeType::kSuccessor) {
      ++tip;
    }
    const Eigen::Vector3d base = truth.node(n.parent).position;
    const Eigen::Vector3d end = truth.node(tip).position;
    if (side_branch % 2 == 0) {
      bare_twigs->push_back({base, end});
      continue;
    }
    leafy_twigs->push_back({base, end});
    for (int l = 0; l < 260; ++l) {
      Eigen::Vector3d v;
      do {
        v = Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
      } while (v.squaredNorm() > 1.0);
      const double t = 0.75 + 0.25 * uni(rng);
      cloud.positions.push_back(base + t * (end - base) + 0.25 * v);
    }
  }
  return cloud;
}

TEST(CloudSkeletonTest, BinFollowsTheCloudTwigsInTheBareCrownNoneInTheLeaves) {
  const PlantGraph truth = TwigTreeSkeleton(0.6);
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> leafy, bare;
    const PointCloud cloud = HalfLeafyTwigScan(truth, seed, &leafy, &bare);
    ASSERT_EQ(leafy.size(), 12u);
    ASSERT_EQ(bare.size(), 12u);
    const auto run = [&](const CloudSkeletonOptions& options,
                         CloudSkeletonSummary* summary) {
      PlantGraph g;
      EXPECT_TRUE(SkeletonFromCloud(cloud, options, &g, summary).ok());
      ExpectInvariants(g);
      // A bare twig is found when a skeleton node lies within 6 cm of the
      // outer 40 % of its axis.
      int found = 0;
      for (const auto& [a, b] : bare) {
        const Eigen::Vector3d from = a + 0.6 * (b - a);
        bool hit = false;
        for (int i = 0; i < g.size() && !hit; ++i) {
          hit = SegmentDistance(g.node(i).position, from, b) < 0.06;
        }
        found += hit;
      }
      // Tips in the foliage: childless nodes within 40 cm of a leafy twig
      // (its 12 twig tips and the ends of 3 side branches are true).
      std::vector<int> children(g.size(), 0);
      for (int i = 1; i < g.size(); ++i) ++children[g.node(i).parent];
      int leaf_tips = 0;
      for (int i = 1; i < g.size(); ++i) {
        if (children[i] > 0) continue;
        for (const auto& [a, b] : leafy) {
          if (SegmentDistance(g.node(i).position, a, b) < 0.4) {
            ++leaf_tips;
            break;
          }
        }
      }
      std::cerr << summary->BriefReport() << "\nbare twigs found " << found
                << " of 12, tips in the leaves " << leaf_tips << "\n";
      return std::make_pair(found, leaf_tips);
    };
    CloudSkeletonSummary adaptive;
    const auto [found, leaf_tips] = run(CloudSkeletonOptions(), &adaptive);
    EXPECT_GT(adaptive.fine_bin_points, 0);
    // The coarse bin everywhere (as before the bin followed the cloud).
    CloudSkeletonOptions coarse;
    coarse.bin_width = adaptive.bin_width;
    CloudSkeletonSummary s_coarse;
    const auto [found_coarse, leaf_tips_coarse] = run(coarse, &s_coarse);
    // The fine bin everywhere.
    CloudSkeletonOptions fine;
    fine.bin_width = 0.6 * adaptive.bin_width;
    CloudSkeletonSummary s_fine;
    const auto [found_fine, leaf_tips_fine] = run(fine, &s_fine);
    // Seeds 1-3: bare twigs found 7-8 of 12 (coarse bin everywhere 2-4, fine
    // bin everywhere 4-5); tips in the leaves 4-6, as many as with the coarse
    // bin (4-6), the fine bin everywhere 6-8. (The twigs inside the leaves
    // are not resolved by any bin: 15 true ends there.)
    EXPECT_GE(found, 6);
    EXPECT_GT(found, found_coarse);
    EXPECT_GE(found, found_fine);
    EXPECT_LE(leaf_tips, leaf_tips_coarse + 1);
    EXPECT_LT(leaf_tips, leaf_tips_fine);
  }
}

TEST(CloudSkeletonTest, GivenBaseAndDeterministic) {
  const PointCloud cloud = SyntheticTreeScan(SyntheticScanOptions());
  CloudSkeletonOptions o;
  PlantGraph a, b;
  ASSERT_TRUE(SkeletonFromCloud(cloud, o, &a).ok());
  ASSERT_TRUE(SkeletonFromCloud(cloud, o, &b).ok());
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.node(i).position, b.node(i).position);
    EXPECT_EQ(a.node(i).radius, b.node(i).radius);
  }
  o.has_base = true;
  o.base = Eigen::Vector3d(0, 0, 0);
  PlantGraph c;
  ASSERT_TRUE(SkeletonFromCloud(cloud, o, &c).ok());
  EXPECT_LT(c.node(0).position.norm(), 0.1);
}

TEST(CloudSkeletonTest, DegenerateCloudsGiveClearErrors) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d::Zero());
  PointCloud empty;
  Status s = SkeletonFromCloud(empty, CloudSkeletonOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("empty"), std::string::npos) << s.message();

  PointCloud one;
  one.positions.push_back(Eigen::Vector3d(1, 2, 3));
  s = SkeletonFromCloud(one, CloudSkeletonOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("only 1 point;"), std::string::npos)
      << s.message();

  PointCloud plane;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      plane.positions.push_back(Eigen::Vector3d(0.02 * i, 0.02 * j, 0.01 * i));
    }
  }
  s = SkeletonFromCloud(plane, CloudSkeletonOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("plane"), std::string::npos) << s.message();

  PointCloud nan = SyntheticTreeScan(SyntheticScanOptions());
  nan.positions[17].y() = std::numeric_limits<double>::quiet_NaN();
  s = SkeletonFromCloud(nan, CloudSkeletonOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("point 17 has a non-finite"), std::string::npos)
      << s.message();

  PointCloud two = SyntheticTreeScan(SyntheticScanOptions());
  SyntheticScanOptions other;
  other.offset = Eigen::Vector3d(8, 0, 0);
  other.seed = 9;
  for (const auto& p : SyntheticTreeScan(other).positions) {
    two.positions.push_back(p);
  }
  s = SkeletonFromCloud(two, CloudSkeletonOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("two plants?"), std::string::npos) << s.message();
  // Nothing written on error.
  EXPECT_EQ(g.size(), 1);

  CloudSkeletonOptions bad;
  bad.bin_width = -1;
  s = SkeletonFromCloud(one, bad, &g);
  EXPECT_NE(s.message().find("bin_width"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace plantkit
