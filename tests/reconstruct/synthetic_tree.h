#ifndef PLANTKIT_TESTS_RECONSTRUCT_SYNTHETIC_TREE_H_
#define PLANTKIT_TESTS_RECONSTRUCT_SYNTHETIC_TREE_H_

// A tree of known geometry (trunk, six main branches on a golden-angle
// spiral, two laterals on each) and a simulated scan of its bark: points on
// the cylinder surfaces with Gaussian noise, density uneven around each axis
// (one side seen by the scanner), an occlusion gap across the trunk and
// half-occluded main branches. Shared by the skeleton tests and the bench.

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/point_cloud.h"

namespace plantkit {
namespace testing {

struct SyntheticScanOptions {
  double scale = 1.0;          ///< 1: a 5 m tree; 0.006: a 3 cm seedling
  int target_points = 15000;   ///< approximate point count
  double noise = 0.003;        ///< [m at scale 1] Gaussian, per axis
  bool occlusion = true;       ///< trunk gap and half-hidden branches
  bool uneven_density = true;  ///< one side 1.7x, the other 0.3x
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] added to all
  unsigned seed = 7;
};

/// The true skeleton (radii included) at scale 1, before offset.
inline PlantGraph SyntheticTreeSkeleton(double scale = 1.0) {
  PlantGraph g;
  const double h = 5.0, r_base = 0.10, r_top = 0.04;
  const int trunk_steps = 20;
  std::vector<int> trunk;
  trunk.push_back(g.AddRoot(Eigen::Vector3d::Zero(), r_base * scale));
  for (int i = 1; i <= trunk_steps; ++i) {
    const double z = h * i / trunk_steps;
    trunk.push_back(g.AddNode(trunk.back(), EdgeType::kSuccessor,
                              Eigen::Vector3d(0, 0, z) * scale,
                              (r_base + (r_top - r_base) * z / h) * scale));
  }
  const double golden = 137.5 * M_PI / 180.0;
  for (int b = 0; b < 6; ++b) {
    const int at = trunk[6 + 2 * b];  // 1.5 m to 4.0 m
    const double az = b * golden, incl = 50.0 * M_PI / 180.0;
    const Eigen::Vector3d dir(std::sin(incl) * std::cos(az),
                              std::sin(incl) * std::sin(az), std::cos(incl));
    const double len = 1.8 - 0.15 * b;
    const int steps = 9;
    std::vector<int> axis{at};
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      axis.push_back(g.AddNode(
          axis.back(), s == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
          g.node(at).position + dir * len * t * scale,
          (0.035 - 0.025 * t) * scale, BranchType::kMainBranch));
    }
    for (int l = 0; l < 2; ++l) {
      const int on = axis[l == 0 ? 4 : 6];
      const double side = l == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d across =
          dir.cross(Eigen::Vector3d::UnitZ()).normalized();
      const Eigen::Vector3d ldir =
          (0.5 * dir + 0.8 * side * across + 0.35 * Eigen::Vector3d::UnitZ())
              .normalized();
      int prev = on;
      for (int s = 1; s <= 4; ++s) {
        const double t = s / 4.0;
        prev =
            g.AddNode(prev, s == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                      g.node(on).position + ldir * 0.6 * t * scale,
                      (0.012 - 0.006 * t) * scale, BranchType::kLateralBranch);
      }
    }
  }
  return g;
}

/// Samples the bark of SyntheticTreeSkeleton(options.scale).
inline PointCloud SyntheticTreeScan(const SyntheticScanOptions& o) {
  const PlantGraph g = SyntheticTreeSkeleton(o.scale);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, o.noise * o.scale);
  const std::vector<int> axis_of = g.AxisOfNodes();
  double area = 0.0;
  for (int i = 1; i < g.size(); ++i) {
    const PlantNode& n = g.node(i);
    const PlantNode& p = g.node(n.parent);
    area += M_PI * (n.radius + p.radius) * (n.position - p.position).norm();
  }
  const double per_area = o.target_points / area;
  PointCloud cloud;
  for (int i = 1; i < g.size(); ++i) {
    const PlantNode& n = g.node(i);
    const PlantNode& p = g.node(n.parent);
    const Eigen::Vector3d a = p.position, b = n.position;
    const double len = (b - a).norm();
    const Eigen::Vector3d d = (b - a) / len;
    const Eigen::Vector3d helper = std::abs(d.z()) < 0.9
                                       ? Eigen::Vector3d::UnitZ()
                                       : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d e1 = d.cross(helper).normalized();
    const Eigen::Vector3d e2 = d.cross(e1);
    // A branch starts at the bark of its bearing axis, not at its centre.
    const double t0 =
        n.edge == EdgeType::kBranch ? std::min(0.9, p.radius / len) : 0.0;
    const int count = static_cast<int>(
        std::round(M_PI * (n.radius + p.radius) * len * per_area * (1 - t0)));
    for (int c = 0; c < count; ++c) {
      const double t = t0 + (1 - t0) * uni(rng);
      double theta = 2 * M_PI * uni(rng);
      if (o.uneven_density) {
        // Rejection: density 0.3 .. 1.7 of the mean around the axis.
        while (uni(rng) * 1.7 > 1.0 + 0.7 * std::cos(theta)) {
          theta = 2 * M_PI * uni(rng);
        }
      }
      const Eigen::Vector3d centre = a + t * (b - a);
      const double z = centre.z() / o.scale;
      if (o.occlusion) {
        if (axis_of[i] == 0 && z > 2.6 && z < 2.72) continue;  // trunk gap
        const int axis = axis_of[i];
        if ((axis == 1 || axis == 7) && theta > M_PI / 2 &&
            theta < 1.5 * M_PI) {
          continue;  // half of two main branches hidden
        }
      }
      const double r = p.radius + (n.radius - p.radius) * t;
      Eigen::Vector3d q =
          centre + r * (std::cos(theta) * e1 + std::sin(theta) * e2);
      q += Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      cloud.positions.push_back(q + o.offset);
    }
  }
  return cloud;
}

}  // namespace testing
}  // namespace plantkit

#endif  // PLANTKIT_TESTS_RECONSTRUCT_SYNTHETIC_TREE_H_
