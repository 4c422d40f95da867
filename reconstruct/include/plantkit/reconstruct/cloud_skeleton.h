#ifndef PLANTKIT_RECONSTRUCT_CLOUD_SKELETON_H_
#define PLANTKIT_RECONSTRUCT_CLOUD_SKELETON_H_

/// \file
/// A PlantGraph from the point cloud of one plant (a tree, a vine, a
/// seedling): the geodesic level-set method of Xu et al. 2007 with
/// scale-aware pruning and fitted radii.
///
///  1. k-nearest-neighbour graph (FLANN kd-tree), edges up to `max_gap`;
///     separate parts of the cloud (occlusion gaps) are bridged by their
///     shortest link when it is shorter than `max_gap`, small unreachable
///     parts (noise) are dropped, a large unreachable part is an error (two
///     plants in one cloud).
///  2. Base: the largest connected cluster of the lowest `bin_width` slab
///     (or the points near `base` when given). Dijkstra shortest paths from it.
///  3. Level sets: geodesic distance binned by `bin_width`, each bin split
///     into connected clusters. The bin follows the cloud: on strings of
///     evenly spaced points (leaf-free twigs of a space-subsampled scan: no
///     isolated points around, the k-th neighbour far) it is 0.6 x
///     `bin_width`, elsewhere (bark surfaces, foliage) `bin_width`; the
///     level sets run on the geodesic distance in local bins; a cluster
///     spanning a leafy crown (wider than a stem section, feeding children far
///     apart) is split by the shortest-path tree into the cells of the nodes it
///     feeds. A cluster's centroid is a skeleton node, its parent the cluster
///     its shortest path enters from.
///  4. Pruning: a side branch is removed when it reaches less than
///     `min_branch_length` beyond the bark of its bearing stem plus one more
///     stem radius (the radius: median distance of the bearing cluster's
///     points to its axis); a scale in metres derived from the point spacing,
///     not AdTree's fixed subtree ratio.
///  5. Radii: a robust (Cauchy loss) cylinder fit with Ceres around every node;
///     where a fit is unreliable (few points, thinner than the point spacing,
///     poor angular coverage, large residuals, or far above the taper law) the
///     radius comes from the pipe-model prior r = a W^b (W: [m] length of
///     skeleton carried by the node), a and b fitted to the reliable nodes.
///     Radii are then made non-increasing toward the tips.
///
/// Every scale is in metres; 0 means "derived from the cloud" (see the
/// fields). The output is in the cloud's frame, except for georeferenced
/// clouds (a coordinate beyond 1 km), which are recentred: the summary and the
/// root node's feature "local_origin_m" ("x y z") record the origin.

#include <Eigen/Core>
#include <functional>
#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/point_cloud.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct CloudSkeletonOptions {
  /// Neighbours per point in the graph.
  int neighbours = 10;
  /// [m] width of a geodesic level set, used everywhere; 0: max(5 x point
  /// spacing, plant extent / 125), and 0.6 x that on strings of evenly
  /// spaced points (leaf-free twigs).
  double bin_width = 0.0;
  /// [m] longest link bridging two parts of the cloud; 0: max(3 x bin_width,
  /// plant extent / 40).
  double max_gap = 0.0;
  /// [m] side branches reaching less than this beyond the bark of their
  /// bearing stem plus one more stem radius are pruned; 0: 1.5 x the local
  /// bin width of the side branch's first cluster.
  double min_branch_length = 0.0;
  /// Parts of the cloud that cannot be bridged are dropped when they hold at
  /// most this fraction of the points, else the cloud is refused.
  double max_dropped_fraction = 0.1;
  /// Use `base` [m, cloud frame] as the root instead of the lowest cluster.
  bool has_base = false;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  /// Fit radii (Ceres); false leaves every radius at the pipe-model prior
  /// scaled from the cluster spread.
  bool fit_radii = true;
  /// Reject clouds with more points than this.
  int max_points = 50000000;
  /// Called with (fraction done in [0, 1], stage name); may be empty.
  std::function<void(double, const std::string&)> progress;

  /// False, naming the field, for a value out of range.
  bool IsValid(std::string* error) const;
};

struct CloudSkeletonSummary {
  int input_points = 0;
  int used_points = 0;         ///< points reached from the base
  int dropped_points = 0;      ///< in parts that could not be bridged
  int bridged_parts = 0;       ///< separate parts joined across a gap
  double point_spacing = 0.0;  ///< [m] median nearest-neighbour distance
  double bin_width = 0.0;      ///< [m] as used (the coarse bin)
  /// Points given the fine bin (kFineBin x bin_width): strings of evenly
  /// spaced points (leaf-free twigs); 0 when bin_width is set.
  int fine_bin_points = 0;
  double max_gap = 0.0;            ///< [m] as used
  double min_branch_length = 0.0;  ///< [m] as used (on the coarse bin)
  bool recentred = false;
  /// [m] subtracted from every point (zero when not recentred).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int clusters = 0;         ///< level-set clusters before pruning
  int pruned_branches = 0;  ///< side branches removed
  int nodes = 0;
  int tips = 0;
  int radius_fits = 0;           ///< cylinder fits attempted
  int radius_fits_reliable = 0;  ///< used as fitted
  double taper_a = 0.0;          ///< pipe-model prior r = a W^b
  double taper_b = 0.0;
  double seconds = 0.0;  ///< wall time

  /// One line: points, scales, nodes, tips, fits, time.
  std::string BriefReport() const;
};

/// Extracts the skeleton of the plant in `cloud` into *graph (replaced).
/// kInvalidInput with a clear message for an empty, too small, flat, non-finite
/// or multi-plant cloud; *graph is untouched on error.
Status SkeletonFromCloud(const PointCloud& cloud,
                         const CloudSkeletonOptions& options,
                         PlantGraph* graph,
                         CloudSkeletonSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_CLOUD_SKELETON_H_
