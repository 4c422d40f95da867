#ifndef PLANTKIT_RECONSTRUCT_SKELETON_METRICS_H_
#define PLANTKIT_RECONSTRUCT_SKELETON_METRICS_H_

/// \file
/// The structural figures foresters and agronomists report for a skeleton
/// (from any source: digitizer, MTG, point cloud, QSM cylinders), and the
/// distances between two skeletons.

#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"

namespace plantkit {

struct SkeletonMetrics {
  int nodes = 0;
  int tips = 0;      ///< nodes without children (the root excluded)
  int branches = 0;  ///< axes other than the trunk
  int max_order = 0;
  double total_length = 0.0;  ///< [m] sum of internode lengths
  double height = 0.0;        ///< [m] highest node above the root
  /// [m] stem diameter 1.3 m above the root (breast height): 2 r interpolated
  /// on the trunk internode crossing that height, else on the thickest
  /// internode crossing it; has_dbh false when nothing reaches 1.3 m or the
  /// radii are unknown there.
  bool has_dbh = false;
  double dbh = 0.0;
  /// [m^3] sum of the frustum volumes of the internodes (radii of both end
  /// nodes; an unknown radius counts 0).
  double volume = 0.0;
};

/// Breast height above the root used by `dbh`.
constexpr double kBreastHeight = 1.3;  // [m]

SkeletonMetrics ComputeSkeletonMetrics(const PlantGraph& graph);

/// Distances from the nodes of one skeleton to the internode segments of
/// another.
struct NodeDistances {
  int count = 0;
  double mean = 0.0;  ///< [m]
  double rmsd = 0.0;  ///< [m] root mean square
  double p95 = 0.0;   ///< [m] 95th percentile (nearest rank)
  double max = 0.0;   ///< [m]
};

/// For every node of `from`, the distance to the nearest internode of `to`
/// (to its root when `to` has one node). Empty `from` or `to` gives count 0.
/// Exact; segments are pruned by a bounding-sphere test, worst case
/// O(|from| |to|).
NodeDistances NodeToSkeletonDistances(const PlantGraph& from,
                                      const PlantGraph& to);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_SKELETON_METRICS_H_
